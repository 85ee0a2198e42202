//! Torsion: circle and tube (τ = T r/J, exact), the rectangle (Saint-Venant's coefficients
//! β, α of J = β a t³ and τ_max = T/(α a t²), against the table of Timoshenko & Goodier,
//! *Theory of Elasticity*, 3rd ed. 1970, §109, given to three digits), and shapes' stresses
//! under single loads.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rodchain::rod::{saint_venant, ElementModel, Material, Rod, SectionShape, StressModel};
use rodchain::solve::peak_stress;

use super::common::{dead, solved};

/// a/t, k₁ = β, k₂ = α from Timoshenko & Goodier's table (§109).
const TABLE: [(f64, f64, f64); 9] = [
    (1.0, 0.141, 0.208),
    (1.5, 0.196, 0.231),
    (2.0, 0.229, 0.246),
    (2.5, 0.249, 0.258),
    (3.0, 0.263, 0.267),
    (4.0, 0.281, 0.282),
    (5.0, 0.291, 0.291),
    (10.0, 0.312, 0.312),
    (1e6, 1.0 / 3.0, 1.0 / 3.0),
];

#[test]
fn saint_venant_coefficients_match_timoshenko_and_goodier_to_their_three_digits() {
    for (aspect, beta, alpha) in TABLE {
        let (b, a) = saint_venant(aspect);
        // the table rounds to 3 digits: ±5e-4, and a little for its own rounding
        assert!(
            (b - beta).abs() < 7e-4,
            "a/t = {aspect}: β = {b}, table {beta}"
        );
        assert!(
            (a - alpha).abs() < 7e-4,
            "a/t = {aspect}: α = {a}, table {alpha}"
        );
    }
}

/// The largest von Mises stress of a rod of `shape` under a tip torque T, solved.
fn torsion_peak(shape: SectionShape, torque: f64) -> f64 {
    let model = StressModel::new(shape, None);
    let rod = Rod::new(0.5, model.section, Material::STEEL);
    let s = solved(
        rod,
        ElementModel::Thin,
        100,
        dead(Vector3::zeros(), Vector3::new(0.0, 0.0, torque)),
    );
    for w in &s.sections() {
        assert!(
            (w.moment.z - torque).abs() < 1e-9 * torque,
            "T = {:?}",
            w.moment
        );
    }
    peak_stress(&s.sections(), &model)
        .expect("sections")
        .stress
        .von_mises
}

#[test]
fn torsion_of_circle_and_tube_is_t_r_over_j() {
    let t = 2.0;
    let r = 2e-3;
    let vm = torsion_peak(SectionShape::Circle { radius: r }, t);
    let exact = 3f64.sqrt() * t * r / (PI * r.powi(4) / 2.0);
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "circle σ_vM {vm:e}, √3·Tr/J {exact:e}"
    );
    let (ro, ri) = (2e-3, 1.5e-3);
    let vm = torsion_peak(
        SectionShape::Tube {
            outer_radius: ro,
            inner_radius: ri,
        },
        t,
    );
    let exact = 3f64.sqrt() * t * ro / (PI * (ro.powi(4) - ri.powi(4)) / 2.0);
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "tube σ_vM {vm:e}, √3·Tr_o/J {exact:e}"
    );
}

#[test]
fn torsion_of_rectangles_is_t_over_alpha_a_t_squared() {
    for (aspect, _, alpha) in &TABLE[..8] {
        let (a, t) = (aspect * 1e-3, 1e-3);
        for (width, height) in [(a, t), (t, a)] {
            let vm = torsion_peak(SectionShape::Rectangle { width, height }, 0.5);
            let exact = 3f64.sqrt() * 0.5 / (alpha * a * t * t);
            // α to three digits: 0.0005/0.208 = 2.4e-3 at worst
            let rel = (vm - exact).abs() / exact;
            assert!(
                rel < 3.5e-3,
                "{width}×{height}: σ_vM {vm:e}, table {exact:e}"
            );
        }
    }
}

#[test]
fn square_torsion_stress_is_the_same_at_the_middle_of_every_side() {
    let shape = SectionShape::Rectangle {
        width: 1.0,
        height: 1.0,
    };
    let j = shape.section().izz;
    let (_, alpha) = saint_venant(1.0);
    for (x, y) in [(0.5, 0.0), (0.0, 0.5), (-0.5, 0.0), (0.0, -0.5)] {
        let p = shape.recovery_point(x, y);
        let tau = p.torsion.norm();
        // τ_max = T/(α a t²) per unit T at the mid-sides; tangent to the boundary
        assert!(
            (tau - 1.0 / alpha).abs() < 1e-6 / alpha,
            "({x}, {y}): {tau}·T"
        );
        assert!(p.torsion.dot(&nalgebra::Vector2::new(x, y)).abs() < 1e-9 * tau);
        // and turning with the torque: (−y, x) direction
        assert!(p.torsion.dot(&nalgebra::Vector2::new(-y, x)) > 0.0);
        let _ = j;
    }
}

#[test]
fn shear_from_shear_force_is_jourawski_at_the_neutral_axis() {
    // 4V/3A (circle, ellipse), 3V/2A (rectangle), 2V/A (a thin tube's limit)
    let cases = [
        (SectionShape::Circle { radius: 1.0 }, 4.0 / 3.0),
        (
            SectionShape::Ellipse {
                semi_x: 2.0,
                semi_y: 1.0,
            },
            4.0 / 3.0,
        ),
        (
            SectionShape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            1.5,
        ),
        (
            SectionShape::Tube {
                outer_radius: 1.0,
                inner_radius: 0.999,
            },
            2.0,
        ),
    ];
    for (shape, k) in cases {
        let a = shape.section().area;
        let (half_x, _) = match &shape {
            SectionShape::Circle { radius } => (*radius, 0),
            SectionShape::Ellipse { semi_x, .. } => (*semi_x, 0),
            SectionShape::Rectangle { width, .. } => (width / 2.0, 0),
            SectionShape::Tube { outer_radius, .. } => (*outer_radius, 0),
            SectionShape::General { .. } => unreachable!(),
        };
        // V_y at the neutral axis y = 0, on the boundary x = half width
        let p = shape.recovery_point(half_x, 0.0);
        let got = p.shear_y.y * a;
        assert!(
            (got - k).abs() < 2e-3 * k,
            "{shape:?}: {got}·V/A, expected {k}"
        );
    }
}

#[test]
fn ellipse_torsion_stress_is_two_t_over_pi_a_b_squared_at_the_minor_axis() {
    let (a, b) = (3e-3, 1e-3);
    let vm = torsion_peak(
        SectionShape::Ellipse {
            semi_x: a,
            semi_y: b,
        },
        1.0,
    );
    let exact = 3f64.sqrt() * 2.0 / (PI * a * b * b);
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "σ_vM {vm:e}, √3·2T/(πab²) {exact:e}"
    );
}
