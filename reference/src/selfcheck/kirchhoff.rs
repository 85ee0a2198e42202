//! The Kirchhoff shooting solver: statics, linear theory, resolution independence.

use super::{rel, EI, GJ, L};
use crate::kirchhoff::{self, Rod, ShootOptions};
use crate::rotation_distance;
use nalgebra::{Rotation3, Vector3};

#[test]
fn kirchhoff_base_reaction_balances_applied_loads() {
    // Anisotropic rod, 3D tip force and moment, gravity-like distributed force:
    // Σ F = −n(0) + f + qL = 0 and Σ M_0 = −m(0) + p_L × f + M + (∫p ds) × q = 0.
    let rod = Rod::new(L, 2.1, EI, GJ).unwrap();
    let f = Vector3::new(1.5, -2.0, 0.7) * (EI / (L * L));
    let m = Vector3::new(0.3, -0.5, 0.8) * (EI / L);
    let q = Vector3::new(0.0, 0.4, -1.2) * (EI / L.powi(3));
    let ki = kirchhoff::solve_load(&rod, &f, &m, &q).unwrap();
    let sum_f = ki.base_force + f + q * L;
    let sum_m = ki.base_moment + ki.tip_position.cross(&f) + m + ki.first_moment.cross(&q);
    println!(
        "statics: |ΣF| L²/EI {:.1e}, |ΣM| L/EI {:.1e}, tip {:?}",
        sum_f.norm() * L * L / EI,
        sum_m.norm() * L / EI,
        ki.tip_position.as_slice()
    );
    assert!(sum_f.norm() < 1e-12 * EI / (L * L));
    assert!(sum_m.norm() < 1e-11 * EI / L);
    assert!((ki.tip_force - f).norm() < 1e-12 * EI / (L * L));
    assert!((ki.tip_moment - m).norm() < 1e-12 * EI / L);
}

#[test]
fn kirchhoff_small_loads_match_linear_beam_theory_and_axis_convention() {
    // EI_xx governs bending in y (rotation about body x), EI_yy bending in x.
    // Uniform load: w = q L⁴/(8 EI); tip force: w = F L³/(3 EI); torque:
    // twist = T L/GJ.  Load level 1e-5 → nonlinear corrections ~1e-10.
    let (eixx, eiyy) = (1.3, 4.1);
    let rod = Rod::new(L, eixx, eiyy, GJ).unwrap();
    let eps = 1e-5;
    let q = Vector3::new(eps * eiyy / L.powi(3), eps * eixx / L.powi(3), 0.0);
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &Vector3::zeros(), &q).unwrap();
    let (ex, ey) = (
        rel(ki.tip_position.x, eps * L / 8.0),
        rel(ki.tip_position.y, eps * L / 8.0),
    );
    let f = Vector3::new(0.0, eps * eixx / (L * L), 0.0);
    let kf = kirchhoff::solve_load(&rod, &f, &Vector3::zeros(), &Vector3::zeros()).unwrap();
    let ef = rel(kf.tip_position.y, eps * L / 3.0);
    let t = Vector3::new(0.0, 0.0, 0.3 * GJ / L);
    let kt = kirchhoff::solve_load(&rod, &Vector3::zeros(), &t, &Vector3::zeros()).unwrap();
    let et = (kt.tip_rotation.matrix()
        - Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3).matrix())
    .abs()
    .max();
    println!(
        "linear Kirchhoff: rel err q_x {ex:.1e}, q_y {ey:.1e}, F_y {ef:.1e}; torsion {et:.1e}"
    );
    assert!(ex < 1e-8 && ey < 1e-8 && ef < 1e-8 && et < 1e-12);
}

#[test]
fn kirchhoff_solution_is_resolution_independent() {
    // Same large inclined load at two resolutions and with simple vs multiple
    // shooting: agreement bounds the discretisation error of the reference.
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let p = 30.0 * EI / (L * L);
    let beta: f64 = 2.2;
    let f = Vector3::new(p * beta.sin(), 0.3 * p, p * beta.cos());
    let m = Vector3::new(0.2, 0.1, -0.4) * (EI / L);
    let a = kirchhoff::solve_load(&rod, &f, &m, &Vector3::zeros()).unwrap();
    let fine = ShootOptions {
        steps: 8192,
        segments: 16,
        ..Default::default()
    };
    let b = kirchhoff::solve_load_with(&rod, &f, &m, &Vector3::zeros(), &fine).unwrap();
    let dp = (a.tip_position - b.tip_position).norm() / L;
    let dr = rotation_distance(&a.tip_rotation, &b.tip_rotation);
    println!(
        "resolution: |dp|/L {dp:.1e}, dR {dr:.1e}, estimates {:.1e} / {:.1e}",
        a.error_estimate / L,
        b.error_estimate / L
    );
    assert!(dp < 1e-12 && dr < 1e-12);
}
