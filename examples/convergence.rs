//! Prints the accuracy-against-cost table of the README: tip error against independent
//! references and the wall time of one cold solve, for n = 10 … 160.
//!
//! `cargo run --release --example convergence`

use rodchain_reference as reference;

use std::time::Instant;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, Solution, SolveParams, TipCondition};

fn rod(length: f64) -> Rod {
    Rod {
        length,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    }
}

/// The best of five cold solves [s] and the solution.
fn timed(problem: &Problem) -> (f64, Solution) {
    let params = SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    };
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..5 {
        let t = Instant::now();
        let s = solve(problem, &params, None).expect("converges");
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(s);
    }
    (best, last.expect("five runs"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r = rod(1.0);
    let ei = r.bending_stiffness_y();
    let gj = r.torsional_stiffness();
    let dead = |f: Vector3<f64>, m: Vector3<f64>| TipCondition::Load {
        wrench: Wrench::new(m, f),
        frame: LoadFrame::World,
    };
    let cantilever = reference::elastica::cantilever_tip_force(1.0, ei, 10.0 * ei, 0.0)
        .map_err(|e| format!("{e:?}"))?;
    let m_helix = reference::helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let helix =
        reference::helix::pure_couple(1.0, ei, gj, m_helix).map_err(|e| format!("{e:?}"))?;
    let short = rod(0.1);
    let guided =
        reference::guided::fixed_guided_through(ei, 0.03, 0.075).map_err(|e| format!("{e:?}"))?;
    let guide = TipCondition::Guide {
        world_from_guide: Isometry3::from_parts(
            Translation3::new(0.03, 0.0, 0.075),
            UnitQuaternion::identity(),
        ),
        total_length: 0.115,
    };
    println!("| n | cantilever α = 10 (planar): tip error / L | time (ms) | 1.5-turn helix (thin): tip error / L | time (ms) | guide (planar): l error / l | time (ms) |");
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for n in [10, 20, 40, 50, 80, 160] {
        let (tc, sc) = timed(&Problem::new(
            r,
            ElementModel::Planar,
            n,
            dead(Vector3::new(10.0 * ei, 0.0, 0.0), Vector3::zeros()),
        ));
        let ec = (sc.tip.translation.vector - cantilever.position).norm();
        let (th, sh) = timed(&Problem::new(
            r,
            ElementModel::Thin,
            n,
            dead(Vector3::zeros(), m_helix),
        ));
        let eh = (sh.tip.translation.vector - helix.position).norm();
        let (tg, sg) = timed(&Problem::new(short, ElementModel::Planar, n, guide));
        let eg = (sg.state.length - guided.effective_length).abs() / guided.effective_length;
        println!(
            "| {n} | {ec:.2e} | {:.3} | {eh:.2e} | {:.3} | {eg:.2e} | {:.3} |",
            tc * 1e3,
            th * 1e3,
            tg * 1e3
        );
    }
    Ok(())
}
