//! A rod pinned at both ends, compressed: the pinned–pinned elastica.

use nalgebra::{Isometry3, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, BaseCondition, Problem, SolveParams, TipCondition};
use rodchain_reference::elliptic::complete_agm;

use crate::common::paper_rod;

/// The pinned–pinned elastica with end rotation α (the tangent's angle to the chord at
/// either pin): k = sin(α/2), P L²/EI = 4K(k)², d/L = 2E(k)/K(k) − 1 (Timoshenko & Gere
/// §2.7, the first mode).
fn pinned_pinned(alpha: f64) -> (f64, f64) {
    let k = (alpha / 2.0).sin();
    let (kk, ee) = complete_agm((1.0 - k * k).sqrt());
    (4.0 * kk * kk, 2.0 * ee / kk - 1.0)
}

#[test]
fn scratch_pinned_pinned() {
    let alpha = 1.0;
    let (p, d) = pinned_pinned(alpha);
    for n in [20, 40, 80] {
        let rod = paper_rod(1.0, 0.0);
        let ei = rod.bending_stiffness_y();
        let mut problem = Problem::new(rod, ElementModel::Planar, n, TipCondition::Pin(Vector3::new(0.0, 0.0, d)));
        problem.base = BaseCondition::Pin;
        problem.world_from_base = Isometry3::new(Vector3::zeros(), Vector3::new(0.0, 0.8, 0.0));
        let s = solve(&problem, &SolveParams::default(), None);
        match s {
            Ok(s) => {
                let r = s.base.rotation.to_rotation_matrix();
                let angle = r[(0, 2)].atan2(r[(2, 2)]);
                println!("n {n} angle {angle} (exact {alpha}) P {} (exact {p}) base m {:?} it {} stab {:?}", -s.tip_wrench.force.z / ei, s.base_wrench.moment, s.report.iterations, s.report.stability);
            }
            Err(e) => println!("n {n}: {e}"),
        }
    }
}
