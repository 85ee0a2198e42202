//! Prints the README's table of hard cases: each solved from cold (the snap-through step
//! by step), its result, effort and the check against its independent reference.
//! `cargo run --release --example hard_cases`. The claims are tested in tests/hard_cases.

use std::f64::consts::PI;
use std::time::Instant;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve, LoadFrame, Problem, Solution, SolveError, SolveParams, Stability, TipCondition,
};
use rodchain_reference as reference;

#[path = "hard_cases/issue22.rs"]
mod issue22;

fn glass(length: f64) -> Rod {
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

fn strip() -> Rod {
    let i = PI * 1e-12 / 4.0;
    Rod {
        section: Section::general(PI * 1e-6, 4.0 * i, i, 2.0 * i),
        ..glass(1.0)
    }
}

fn dead(force: Vector3<f64>, moment: Vector3<f64>) -> TipCondition {
    TipCondition::Load {
        wrench: Wrench::new(moment, force),
        frame: LoadFrame::World,
    }
}

fn pose(p: Vector3<f64>, angle_y: f64) -> TipCondition {
    TipCondition::Pose(Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, angle_y, 0.0)),
    ))
}

/// (P, w): the clamped–clamped first mode's compression and middle deflection at chord d·L.
fn clamped_elastica(ei: f64, d: f64) -> (f64, f64) {
    let complete = |k: f64| reference::elliptic::complete_agm((1.0 - k * k).sqrt());
    let k = reference::brent(
        |k| {
            let (kk, ek) = complete(k);
            2.0 * ek / kk - 1.0 - d
        },
        1e-9,
        0.9,
        1e-15,
        "k",
    )
    .expect("modulus");
    let kk = complete(k).0;
    (ei * (4.0 * kk).powi(2), k / kk)
}

/// What a row compares: (the quantity, the reference value, the solution's value).
type Check = Box<dyn Fn(&Solution) -> (String, f64, f64)>;

struct Row {
    case: &'static str,
    problem: Problem,
    check: Check,
    reference: &'static str,
}

fn result(s: &Solution) -> String {
    match s.report.stability {
        Stability::Stable { .. } => "converged, stable".into(),
        Stability::Neutral { .. } => "converged, neutral".into(),
        Stability::Unstable { .. } => "unstable".into(),
        Stability::NotAssessed(_) => "converged (not assessed)".into(),
    }
}

#[allow(clippy::print_stdout, reason = "an example that prints its table")]
fn main() {
    let rod = glass(1.0);
    let ei = rod.bending_stiffness_y();
    let gj = rod.torsional_stiffness();
    let params = SolveParams::default();
    let elastica = |alpha: f64, fz: f64| {
        reference::elastica::cantilever_tip_force(1.0, ei, alpha * ei, fz * ei).expect("elastica")
    };
    let column = 5.0 * PI * PI / 4.0;
    let theta0 = {
        let k_of =
            |t: f64| reference::elliptic::complete_agm((1.0 - (0.5 * t).sin().powi(2)).sqrt()).0;
        let a = column;
        reference::brent(|t| k_of(t) - a.sqrt(), 1e-6, PI - 1e-6, 1e-14, "θ₀").expect("θ₀")
    };
    let critical = reference::second_variation::critical_arc_angle(1.0, ei, gj, 120, PI, 3.0 * PI)
        .expect("Θ_c");
    let arc = |turns: f64| {
        let th = 2.0 * PI * turns;
        TipCondition::TurnedPose {
            position: Vector3::new((1.0 - th.cos()) / th, 0.0, th.sin() / th),
            rotation_vector: Vector3::new(0.0, th, 0.0),
        }
    };
    let (p7, w7) = clamped_elastica(strip().bending_stiffness_y(), 0.7);
    let (p3, _) = clamped_elastica(strip().bending_stiffness_y(), 0.3);
    let tip3 = elastica(3.0, 0.0);
    let mut rows: Vec<Row> = Vec::new();
    for (case, alpha, n) in [
        ("dead force α = 1000", 1000.0, 200),
        ("dead force α = 1500", 1500.0, 400),
    ] {
        let exact = elastica(alpha, 0.0).position;
        rows.push(Row {
            case,
            problem: Problem::new(
                rod,
                ElementModel::Planar,
                n,
                dead(Vector3::new(alpha * ei, 0.0, 0.0), Vector3::zeros()),
            ),
            check: Box::new(move |s| ("tip x / L".into(), exact.x, s.tip.translation.x)),
            reference: "elliptic elastica",
        });
    }
    let lean = elastica(0.1 * column, -column).position;
    rows.push(Row {
        case: "column 5·P_cr leaning 10 % to +x",
        problem: Problem::new(
            rod,
            ElementModel::Thin,
            100,
            dead(
                Vector3::new(0.1 * column * ei, 0.0, -column * ei),
                Vector3::zeros(),
            ),
        ),
        check: Box::new(move |s| ("tip x / L".into(), lean.x, s.tip.translation.x)),
        reference: "elliptic elastica (inclined load)",
    });
    let lean6 = elastica(2.0 * PI * PI / 4.0 * 1e-6, -2.0 * PI * PI / 4.0).position;
    rows.push(Row {
        case: "column 2·P_cr, imperfection 1e-6",
        problem: Problem::new(
            rod,
            ElementModel::Full,
            60,
            dead(
                Vector3::new(
                    2.0 * PI * PI / 4.0 * 1e-6 * ei,
                    0.0,
                    -2.0 * PI * PI / 4.0 * ei,
                ),
                Vector3::zeros(),
            ),
        ),
        check: Box::new(move |s| ("tip x / L".into(), lean6.x, s.tip.translation.x)),
        reference: "elliptic elastica (inclined load)",
    });
    rows.push(Row {
        case: "perfect column 5·P_cr, n = 1800",
        problem: Problem::new(
            rod,
            ElementModel::Thin,
            1800,
            dead(Vector3::new(0.0, 0.0, -column * ei), Vector3::zeros()),
        ),
        check: Box::new(move |s| {
            (
                "tip angle (rad)".into(),
                theta0,
                (s.tip.rotation * Vector3::z()).z.acos(),
            )
        }),
        reference: "√α = K(sin θ₀/2)",
    });
    for (case, turns) in [
        ("clamped arc, 0.9 turn", 0.9),
        ("clamped arc, 1.1 turn", 1.1),
    ] {
        rows.push(Row {
            case,
            problem: Problem::new(rod, ElementModel::PlanarExtensible, 60, arc(turns)),
            check: Box::new(move |s| {
                (
                    "stable out of plane (1 = yes)".into(),
                    f64::from(u8::from(2.0 * PI * turns < critical)),
                    f64::from(u8::from(matches!(
                        s.report.stability,
                        Stability::Stable { .. }
                    ))),
                )
            }),
            reference: "FE second variation (critical at 1 turn)",
        });
    }
    rows.push(Row {
        case: "one loop: tip at the base, turned 2π",
        problem: Problem::new(
            rod,
            ElementModel::PlanarExtensible,
            60,
            TipCondition::TurnedPose {
                position: Vector3::zeros(),
                rotation_vector: Vector3::new(0.0, 2.0 * PI, 0.0),
            },
        ),
        check: Box::new(move |s| {
            (
                "tip moment / (2πEI/L)".into(),
                1.0,
                s.tip_wrench.moment.y / (2.0 * PI * ei),
            )
        }),
        reference: "circle under a pure moment",
    });
    rows.push(Row {
        case: "strip clamped at 0.7·L (end shortening)",
        problem: Problem::new(
            strip(),
            ElementModel::ThinExtensible,
            60,
            pose(Vector3::new(0.0, 0.0, 0.7), 0.0),
        ),
        check: Box::new(move |s| ("compression (N)".into(), p7, -s.tip_wrench.force.z)),
        reference: "clamped–clamped elastica",
    });
    rows.push(Row {
        case: "strip clamped at 0.7·L, 1 cm offset",
        problem: Problem::new(
            strip(),
            ElementModel::PlanarExtensible,
            60,
            pose(Vector3::new(0.01, 0.0, 0.7), 0.0),
        ),
        check: Box::new(move |s| ("middle deflection / L".into(), w7, s.shape[30].x.abs())),
        reference: "clamped–clamped elastica (no offset)",
    });
    let round = glass(1.0);
    let (_, w7_round) = clamped_elastica(round.bending_stiffness_y(), 0.7);
    rows.push(Row {
        case: "round rod clamped at 0.7·L, 1 cm offset",
        problem: Problem::new(
            round,
            ElementModel::ThinExtensible,
            60,
            pose(Vector3::new(0.01, 0.0, 0.7), 0.0),
        ),
        check: Box::new(move |s| {
            (
                "middle deflection across the offset / L".into(),
                w7_round,
                s.shape[30].y.abs(),
            )
        }),
        reference: "clamped–clamped elastica (no offset)",
    });
    rows.push(Row {
        case: "strip clamped at 0.3·L, inextensible",
        problem: Problem::new(
            strip(),
            ElementModel::Planar,
            60,
            pose(Vector3::new(0.0, 0.0, 0.3), 0.0),
        ),
        check: Box::new(move |s| ("compression (N)".into(), p3, -s.tip_wrench.force.z)),
        reference: "clamped–clamped elastica",
    });
    rows.push(Row {
        case: "α = 3 elastica tip pose, inextensible clamp",
        problem: Problem::new(
            rod,
            ElementModel::Planar,
            60,
            pose(tip3.position, tip3.angle),
        ),
        check: Box::new(move |s| {
            (
                "tip force / P".into(),
                1.0,
                s.tip_wrench.force.x / (3.0 * ei),
            )
        }),
        reference: "elliptic elastica",
    });
    let guide_tip = elastica(5.0, 0.0);
    let (guided, _) = reference::guide_shooting::guided_length(
        ei,
        guide_tip.position.x,
        guide_tip.position.z,
        guide_tip.angle,
        Vector3::new(
            5.0 * ei * guide_tip.angle.cos(),
            5.0 * ei * guide_tip.position.z,
            1.0,
        ),
    )
    .expect("guide shooting");
    rows.push(Row {
        case: "guide at the α = 5 tip pose (L₀ = 1.2 m)",
        problem: {
            let t = guide_tip;
            Problem::new(
                rod,
                ElementModel::Thin,
                60,
                TipCondition::Guide {
                    world_from_guide: Isometry3::from_parts(
                        Translation3::from(t.position),
                        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, t.angle, 0.0)),
                    ),
                    total_length: 1.2,
                },
            )
        },
        check: Box::new(move |s| ("effective length (m)".into(), guided, s.state.length)),
        reference: "guided-elastica shooting",
    });
    // A stretched S-bend (the rod between two carriages): parallel clamps 6 mm aside,
    // stretched 0.3 %; a tensioned beam whose bending is a boundary layer √(EI/T) wide at
    // each end. The linear tensioned beam between clamped ends, at the tension solved, gives
    // the lateral force F = T·k·d / (kL − 2 tanh(kL/2)), k = √(T/EI).
    let taut = glass(0.3);
    let ei_taut = taut.bending_stiffness_y();
    rows.push(Row {
        case: "stretched S-bend: clamps 2 % of L aside, 0.3 % strain",
        problem: Problem::new(
            taut,
            ElementModel::ThinExtensible,
            50,
            pose(Vector3::new(0.006, 0.0, 0.3009), 0.0),
        ),
        check: Box::new(move |s| {
            let (t, d, l) = (s.tip_wrench.force.z, 0.006, 0.3);
            let k = (t.abs() / ei_taut).sqrt();
            let linear = t * d * k / (k * l - 2.0 * (0.5 * k * l).tanh());
            (
                "lateral force (N)".into(),
                linear.abs(),
                s.tip_wrench.force.x.abs(),
            )
        }),
        reference: "linear tensioned beam (at the tension solved)",
    });
    rows.push(Row {
        case: "twist 2 turns, tip held at L",
        problem: Problem::new(
            rod,
            ElementModel::ThinExtensible,
            60,
            TipCondition::TurnedPose {
                position: Vector3::new(0.0, 0.0, 1.0),
                rotation_vector: Vector3::new(0.0, 0.0, 4.0 * PI),
            },
        ),
        check: Box::new(move |s| {
            (
                "coiled (1 = yes)".into(),
                f64::from(u8::from(gj * 4.0 * PI / (2.0 * ei) > 4.4934)),
                f64::from(u8::from(s.shape.iter().any(|p| p.x.hypot(p.y) > 1e-5))),
            )
        }),
        reference: "Greenhill/Zajac, ML/2EI = 4.4934",
    });
    issue22::push_rows(&mut rows, rod, ei, gj);
    println!("| case | model, n | result | iterations | continuation steps | residual | time (ms) | checked | reference | solution |");
    println!("|---|---|---|---:|---:|---:|---:|---|---:|---:|");
    for row in &rows {
        let start = Instant::now();
        let outcome = solve(&row.problem, &params, None);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let model = format!("{}, {}", row.problem.model, row.problem.segments);
        let (s, label) = match &outcome {
            Ok(s) => (s.clone(), result(s)),
            Err(SolveError::Unstable { solution, .. }) => {
                ((**solution).clone(), "unstable (exit 5)".to_string())
            }
            Err(e) => {
                println!(
                    "| {} | {model} | {} | | | | {ms:.2} | | {} | |",
                    row.case,
                    e.status(),
                    row.reference
                );
                continue;
            }
        };
        let (what, exact, value) = (row.check)(&s);
        println!(
            "| {} | {model} | {label} | {} | {} | {:.1e} | {ms:.2} | {what} | {exact:.6} ({}) | {value:.6} |",
            row.case, s.report.iterations, s.report.continuation_steps, s.report.residual, row.reference
        );
    }
    let far = Problem::new(
        rod,
        ElementModel::Planar,
        20,
        TipCondition::Pin(Vector3::new(0.9, 0.0, 1.2)),
    );
    let start = Instant::now();
    let e = solve(&far, &params, None).expect_err("unreachable");
    println!(
        "| pin 1.5·L from the base | planar, 20 | {} (exit 3) | 0 | 0 | | {:.3} | distance | 1.5 | {} |",
        e.status(),
        start.elapsed().as_secs_f64() * 1e3,
        match e {
            SolveError::Unreachable { distance, .. } => format!("{distance:.6}"),
            _ => "?".into(),
        }
    );
}
