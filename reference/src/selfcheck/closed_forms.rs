//! The circle, the helix and the fixed–guided closed forms against Kirchhoff shooting and
//! linear theory.

use super::{rel, EI, GJ, L};
use crate::elastica::pure_moment_circle;
use crate::guided::{fixed_guided, fixed_guided_through};
use crate::helix::{one_and_a_half_turn_moment, pure_couple};
use crate::kirchhoff::{self, Rod, ShootOptions};
use crate::{rot_y, rotation_distance};
use nalgebra::{Rotation3, Vector3};
use std::f64::consts::PI;

#[test]
fn circle_closed_form_matches_kirchhoff_and_helix_for_half_and_full_turn() {
    // Pure moment M_y: half circle (φ = π → tip (2ρ, 0, 0), angle π) and full
    // circle (φ = 2π → tip back at the clamp, frame = identity).
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    for phi in [PI, 2.0 * PI] {
        let m = phi * EI / L;
        let c = pure_moment_circle(L, EI, m).unwrap();
        let rho = EI / m;
        let textbook = Vector3::new(rho * (1.0 - phi.cos()), 0.0, rho * phi.sin());
        let ki = kirchhoff::solve_load(
            &rod,
            &Vector3::zeros(),
            &Vector3::new(0.0, m, 0.0),
            &Vector3::zeros(),
        )
        .unwrap();
        let hx = pure_couple(L, EI, GJ, Vector3::new(0.0, m, 0.0)).unwrap();
        let dk = (c.position - ki.tip_position).norm() / L;
        let dr = rotation_distance(&rot_y(c.angle), &ki.tip_rotation);
        let dh = (c.position - hx.position).norm() / L;
        println!("circle phi {phi:.4}: tip {:?}; vs textbook {:.1e}, Kirchhoff |dp|/L {dk:.1e} dR {dr:.1e}, helix {dh:.1e}",
            c.position.as_slice(), (c.position - textbook).norm() / L);
        assert!((c.position - textbook).norm() < 1e-15 * L);
        assert!(dk < 1e-9 && dr < 1e-9 && dh < 1e-14);
        assert!(rotation_distance(&rot_y(c.angle), &hx.rotation) < 1e-14);
    }
    // M → 0 (Taylor branch) is continuous with the closed form.
    let tiny = pure_moment_circle(L, EI, 1e-7).unwrap();
    let phi = 1e-7 * L / EI;
    assert!(rel(tiny.position.x, L * phi / 2.0) < 1e-12 && tiny.position.z < L);
    assert_eq!(
        pure_moment_circle(L, EI, 0.0).unwrap().position,
        Vector3::new(0.0, 0.0, L)
    );
}

#[test]
fn helix_one_and_a_half_turns_matches_kirchhoff_shooting() {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let m = one_and_a_half_turn_moment(L, EI, GJ);
    let hx = pure_couple(L, EI, GJ, m).unwrap();
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &m, &Vector3::zeros()).unwrap();
    let dp = (hx.position - ki.tip_position).norm() / L;
    let dr = rotation_distance(&hx.rotation, &ki.tip_rotation);
    // Geometry: after 1.5 turns the tip sits diametrically opposite the start
    // on the helix cylinder (2r along +x) and L cos ϑ = L/2 up the axis.
    let geometric = hx.axis * (0.5 * L) + Vector3::x() * (2.0 * hx.radius);
    println!("1.5-turn helix: tip {:?}, radius {:.5}, pitch {:.5}; Kirchhoff |dp|/L {dp:.1e} dR {dr:.1e} (est {:.1e}); geometry {:.1e}",
        hx.position.as_slice(), hx.radius, hx.pitch, ki.error_estimate / L, (hx.position - geometric).norm() / L);
    assert!(dp < 1e-9 && dr < 1e-9);
    assert!((hx.position - geometric).norm() < 1e-14 * L);
    assert!(rel(hx.pitch, L / 3.0) < 1e-14 && m.z > 0.0);
}

#[test]
fn helix_general_couple_matches_kirchhoff_shooting() {
    // Arbitrary 3D couple and GJ ≠ EI: twist enters only the tip frame's roll.
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let m = Vector3::new(0.9, -2.3, 1.7) * (EI / L);
    let hx = pure_couple(L, EI, GJ, m).unwrap();
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &m, &Vector3::zeros()).unwrap();
    let dp = (hx.position - ki.tip_position).norm() / L;
    let dr = rotation_distance(&hx.rotation, &ki.tip_rotation);
    println!("general couple: Kirchhoff |dp|/L {dp:.1e} dR {dr:.1e}");
    assert!(dp < 1e-9 && dr < 1e-9);
    // Changing GJ leaves the centreline unchanged but rolls the tip frame.
    let hx2 = pure_couple(L, EI, 0.5 * GJ, m).unwrap();
    assert!((hx2.position - hx.position).norm() < 1e-15 * L);
    assert!(rotation_distance(&hx2.rotation, &hx.rotation) > 0.1);
}

#[test]
fn fixed_guided_closed_form_matches_kirchhoff_guided_shooting() {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    for ratio in [0.05, 0.3, 0.6, -0.45] {
        let d = ratio * L;
        let g = fixed_guided(L, EI, d).unwrap();
        let ki = kirchhoff::solve_fixed_guided(&rod, d, &ShootOptions::default()).unwrap();
        let fs = EI / (L * L);
        let ms = EI / L;
        let errs = [
            (g.lateral_force - ki.tip_force.x).abs() / fs,
            (g.moment - ki.tip_moment.y).abs() / ms,
            (g.moment - ki.base_moment.y).abs() / ms,
            (g.z_end - ki.tip_position.z).abs() / L,
            (d - ki.tip_position.x).abs() / L,
            ki.tip_force.z.abs() / fs,
            rotation_distance(&ki.tip_rotation, &Rotation3::identity()),
        ];
        let worst = errs.iter().cloned().fold(0.0, f64::max);
        println!("guided d/L {ratio}: P L²/EI {:.6}, M L/EI {:.6}, z_end/L {:.6}; worst mismatch {worst:.1e}",
            g.lateral_force / fs, g.moment / ms, g.z_end / L);
        assert!(worst < 1e-9, "{errs:?}");
    }
}

#[test]
fn fixed_guided_small_offset_matches_linear_theory() {
    // d = 1e-4 L: P = 12 EI d/L³, M = −6 EI d/L², shortening O(d²/L).
    // Nonlinear corrections are relatively O((d/L)²) = 1e-8.
    let d = 1e-4 * L;
    let g = fixed_guided(L, EI, d).unwrap();
    let (ep, em) = (
        rel(g.lateral_force, 12.0 * EI * d / L.powi(3)),
        rel(g.moment, -6.0 * EI * d / (L * L)),
    );
    println!("guided linear limit: rel err P {ep:.1e}, M {em:.1e}");
    assert!(ep < 1e-6 && em < 1e-6 && g.z_end < L);
    // Tiny offsets stay accurate (perpendicular small-load path).
    let d = 1e-9 * L;
    let g = fixed_guided(L, EI, d).unwrap();
    assert!(rel(g.lateral_force, 12.0 * EI * d / L.powi(3)) < 1e-12);
    let t = fixed_guided_through(EI, d, g.z_end).unwrap();
    assert!(rel(t.effective_length, L) < 1e-13);
    assert_eq!(fixed_guided(L, EI, 0.0).unwrap().lateral_force, 0.0);
    assert!(fixed_guided(L, EI, 1.2 * L).is_err());
}

#[test]
fn fixed_guided_through_recovers_effective_length() {
    for ratio in [1e-3, 0.2, 0.5, 0.8, -0.3] {
        let d = ratio * L;
        let g = fixed_guided(L, EI, d).unwrap();
        let t = fixed_guided_through(EI, d, g.z_end).unwrap();
        let (el, ep) = (
            rel(t.effective_length, L),
            rel(t.lateral_force, g.lateral_force),
        );
        println!(
            "guided-through d/L {ratio}: z_g/L {:.6}, rel err length {el:.1e}, force {ep:.1e}",
            g.z_end / L
        );
        assert!(el < 1e-11 && ep < 1e-10 && rel(t.moment, g.moment) < 1e-10);
    }
    assert!(fixed_guided_through(EI, 0.1, -0.2).is_err());
}

/// The guide shooting with the guide's axis along +z is the fixed–guided problem: its
/// effective length and lateral force against the antisymmetry closed form, for a small and
/// a large offset, from linear-theory guesses (f = 12EI x/z³, m₀ = 6EI x/z², l = z).
#[test]
fn guide_shooting_with_an_upright_guide_is_the_fixed_guided_closed_form() {
    use crate::guide_shooting::guided_length;
    for (x, z) in [(0.01, 0.69), (0.3, 0.55)] {
        let exact = fixed_guided_through(EI, x, z).unwrap();
        let guess = Vector3::new(12.0 * EI * x / z.powi(3), 6.0 * EI * x / (z * z), z);
        let (l, f) = guided_length(EI, x, z, 0.0, guess).unwrap();
        assert!(
            rel(l, exact.effective_length) < 1e-9,
            "x = {x}: l = {l}, closed form {}",
            exact.effective_length
        );
        assert!(
            rel(f, exact.lateral_force) < 1e-7,
            "x = {x}: f = {f}, closed form {}",
            exact.lateral_force
        );
    }
    assert!(guided_length(EI, 0.1, 0.5, 0.0, Vector3::new(1.0, 1.0, -1.0)).is_err());
}
