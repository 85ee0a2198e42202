//! Reissner's extensible, shearable rod against linear theory and the Kirchhoff limit, and
//! the centreline integration against the closed forms at every point.

use super::{rel, EI, GJ, L};
use crate::elastica::{cantilever_tip_force, pure_moment_circle};
use crate::helix::{one_and_a_half_turn_moment, pure_couple};
use crate::kirchhoff::{self, Rod};
use nalgebra::Vector3;

/// Soft strains, so that extension and shear are far above round-off:
/// EA L²/EI = 50·0.49/3.2 ≈ 7.7, GA L²/EI ≈ 3.1.
const EA: f64 = 50.0;
const GA: f64 = 20.0;

#[test]
fn reissner_axial_tension_and_small_shear_load_match_linear_theory() {
    let rod = Rod::isotropic(L, EI, GJ)
        .and_then(|r| r.with_strains(EA, GA, GA))
        .unwrap();
    // Pure tension: the rod stays straight and stretches by exactly F L/EA.
    let f = Vector3::new(0.0, 0.0, 0.2 * EA);
    let ki = kirchhoff::solve_load(&rod, &f, &Vector3::zeros(), &Vector3::zeros()).unwrap();
    let ez = rel(ki.tip_position.z, L * (1.0 + 0.2));
    // A lateral load at α = 1e-6: Timoshenko's cantilever δ = FL³/3EI + FL/GA; the
    // nonlinear corrections are O(α²) relative, 1e-12.
    let p = 1e-6 * EI / (L * L);
    let f = Vector3::new(p, 0.0, 0.0);
    let kl = kirchhoff::solve_load(&rod, &f, &Vector3::zeros(), &Vector3::zeros()).unwrap();
    let timoshenko = p * L.powi(3) / (3.0 * EI) + p * L / GA;
    let ex = rel(kl.tip_position.x, timoshenko);
    println!("Reissner: tension rel err {ez:.1e}; Timoshenko deflection rel err {ex:.1e}");
    assert!(ez < 1e-12 && ex < 1e-8, "{ez:e} {ex:e}");
}

#[test]
fn reissner_with_rigid_strains_is_the_kirchhoff_rod() {
    let kirchhoff_rod = Rod::isotropic(L, EI, GJ).unwrap();
    let rigid = kirchhoff_rod
        .with_strains(f64::INFINITY, f64::INFINITY, f64::INFINITY)
        .unwrap();
    let f = Vector3::new(3.0, -1.0, 0.5) * (EI / (L * L));
    let m = Vector3::new(0.2, 0.1, -0.3) * (EI / L);
    let a = kirchhoff::solve_load(&kirchhoff_rod, &f, &m, &Vector3::zeros()).unwrap();
    let b = kirchhoff::solve_load(&rigid, &f, &m, &Vector3::zeros()).unwrap();
    assert_eq!(a.tip_position, b.tip_position);
    assert!(kirchhoff_rod.with_strains(0.0, GA, GA).is_err());
    assert!(kirchhoff_rod.with_strains(EA, f64::NAN, GA).is_err());
}

#[test]
fn centreline_passes_through_the_elastica_tip_the_circle_and_the_helix() {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let zero = Vector3::zeros();
    // Elastica, α = 10: n(0) = F, m(0) = p(L) × F.
    let force = Vector3::new(10.0 * EI / (L * L), 0.0, 0.0);
    let tip = cantilever_tip_force(L, EI, force.x, force.z).unwrap();
    let line = kirchhoff::centreline(&rod, &zero, &force, &tip.position.cross(&force), 16, 64);
    let de = (line[16] - tip.position).norm() / L;
    // Circle and helix: n ≡ 0, m ≡ M, and the part [0, s] is the same problem of length s.
    let m_circle = Vector3::new(0.0, 1.3 * EI / L, 0.0);
    let m_helix = one_and_a_half_turn_moment(L, EI, GJ);
    let mut worst: f64 = 0.0;
    for (m, circle) in [(m_circle, true), (m_helix, false)] {
        let line = kirchhoff::centreline(&rod, &zero, &zero, &m, 20, 64);
        for (k, p) in line.iter().enumerate() {
            let s = L * k as f64 / 20.0;
            let exact = match (circle, k) {
                (_, 0) => Vector3::zeros(),
                (true, _) => pure_moment_circle(s, EI, m.y).unwrap().position,
                (false, _) => pure_couple(s, EI, GJ, m).unwrap().position,
            };
            worst = worst.max((p - exact).norm() / L);
        }
    }
    println!("centreline: elastica tip {de:.1e}, circle and helix points {worst:.1e}");
    // RK4 with Richardson at 64 steps per interval: ~1e-14 per interval; the elastica's
    // perturbations grow like exp(√α s/L) ≈ 24, so 1e-11 leaves a wide margin.
    assert!(de < 1e-11 && worst < 1e-12, "{de:e} {worst:e}");
}
