//! Section forces and stresses against closed forms and independent solutions: the
//! cantilever under a small tip force (M = F(L − s)) and at large deflection (Kirchhoff
//! shooting of the `rodchain-reference` crate, and the elastica's first integral
//! EIθ′²/2 = P(sin θ_L − sin θ) with the elliptic-integral tip angle), a pure moment, a
//! heavy cantilever (M = ρgA(L − s)²/2), the fixed–guided limb (the largest moment at both
//! ends, the closed form), torsion of circle, tube and rectangle (Saint-Venant's
//! coefficients against Timoshenko & Goodier's table), and the 1/n² convergence order.

use rodchain_reference as reference;

mod common;
#[path = "sections/torsion.rs"]
mod torsion;

use common::{dead, paper_rod, solved};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::{ElementModel, Rod, SectionShape, StressModel};
use rodchain::solve::{peak_stress, Solution, TipCondition};

/// The paper's glass-fibre rod (r = 1 mm) as a stress model.
fn circle_model() -> StressModel {
    StressModel::new(SectionShape::Circle { radius: 1e-3 }, None)
}

/// The moment about y carried by each joint section (s, M_y), base and tip excluded.
fn joint_moments(s: &Solution) -> Vec<(f64, f64)> {
    let k = s.sections().len();
    s.sections()[1..k - 1]
        .iter()
        .map(|w| (w.arc_length, w.moment.y))
        .collect()
}

#[test]
fn small_tip_force_moment_is_f_times_l_minus_s_and_peak_stress_is_flr_over_i() {
    // α = FL²/EI = 1e-4: the arm's shortening by the deflection is O(α²) of L(1 − s/L)
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let f = 1e-4 * ei;
    let s = solved(
        rod,
        ElementModel::Planar,
        100,
        dead(Vector3::new(f, 0.0, 0.0), Vector3::zeros()),
    );
    assert_eq!(s.sections().len(), 102);
    for (arc, m) in joint_moments(&s) {
        let exact = f * (1.0 - arc);
        assert!(
            (m - exact).abs() <= 1e-6 * f,
            "s = {arc}: M_y = {m:e}, F(L − s) = {exact:e}"
        );
    }
    let peak = peak_stress(&s.sections(), &circle_model()).expect("sections");
    let exact = f * 1.0 * 1e-3 / rod.section.iyy;
    assert_eq!(peak.arc_length, 0.0, "the largest stress sits at the clamp");
    let rel = (peak.stress.von_mises - exact).abs() / exact;
    assert!(
        rel < 1e-3,
        "σ_vM = {:e}, FLr/I = {exact:e}",
        peak.stress.von_mises
    );
    // the extreme fibres are at x = ±r, and bending towards +x stretches the one at −x
    let (x, sigma) = (peak.stress.position.x, peak.stress.normal);
    assert!(
        (x.abs() - 1e-3).abs() < 1e-12 && sigma * x < 0.0,
        "σ = {sigma:e} at x = {x}"
    );
}

#[test]
fn pure_moment_is_constant_along_the_rod() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let m = 2.0 * ei; // a curvature of 2/L: more than a quarter turn
    let s = solved(
        rod,
        ElementModel::Thin,
        60,
        dead(Vector3::zeros(), Vector3::new(0.0, m, 0.0)),
    );
    for w in &s.sections() {
        let err = (w.moment - Vector3::new(0.0, m, 0.0))
            .norm()
            .max(w.force.norm());
        assert!(
            err < 1e-9 * m,
            "s = {}: {:?} {:?}",
            w.arc_length,
            w.moment,
            w.force
        );
    }
    let peak = peak_stress(&s.sections(), &circle_model()).expect("sections");
    let exact = m * 1e-3 / rod.section.iyy;
    assert!((peak.stress.von_mises - exact).abs() < 1e-9 * exact);
}

/// Kirchhoff shooting of the cantilever under a perpendicular tip force P = αEI/L²: the
/// internal moment m_y(s) at the given arc lengths, integrated from the clamp's state.
fn shooting_moments(rod: &Rod, alpha: f64, at: &[f64]) -> Vec<f64> {
    let ei = rod.bending_stiffness_y();
    let p = alpha * ei / (rod.length * rod.length);
    let krod = reference::kirchhoff::Rod::isotropic(rod.length, ei, rod.torsional_stiffness())
        .expect("rod");
    let exact = reference::kirchhoff::solve_load(
        &krod,
        &Vector3::new(p, 0.0, 0.0),
        &Vector3::zeros(),
        &Vector3::zeros(),
    )
    .expect("shooting");
    let mut state = reference::kirchhoff::RodState::clamp(-exact.base_force, -exact.base_moment);
    let mut s0 = 0.0;
    at.iter()
        .map(|&s| {
            if s > s0 {
                state = reference::kirchhoff::integrate_segment_extrapolated(
                    &krod,
                    &Vector3::zeros(),
                    &state,
                    s - s0,
                    64,
                )
                .0;
                s0 = s;
            }
            state.moment.y
        })
        .collect()
}

/// max_s |M_y(s) − m_y(s)| / max |m_y| over the joints of the planar chain at n, α = 2.
fn large_deflection_error(n: usize) -> f64 {
    let rod = paper_rod(1.0, 0.0);
    let alpha = 2.0;
    let p = alpha * rod.bending_stiffness_y();
    let s = solved(
        rod,
        ElementModel::Planar,
        n,
        dead(Vector3::new(p, 0.0, 0.0), Vector3::zeros()),
    );
    let joints = joint_moments(&s);
    let arcs: Vec<f64> = joints.iter().map(|j| j.0).collect();
    let exact = shooting_moments(&rod, alpha, &arcs);
    let scale = exact.iter().fold(0.0f64, |a, m| a.max(m.abs()));
    joints
        .iter()
        .zip(&exact)
        .map(|((_, m), e)| (m - e).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn large_deflection_moment_matches_kirchhoff_shooting_within_1e_3_at_n_100() {
    let err = large_deflection_error(100);
    assert!(err < 1e-3, "α = 2: moment error {err:e} of the largest");
}

#[test]
fn large_deflection_moment_error_falls_as_one_over_n_squared() {
    let (e1, e2) = (large_deflection_error(50), large_deflection_error(100));
    let ratio = e1 / e2;
    assert!(
        (3.5..4.5).contains(&ratio),
        "errors {e1:e}, {e2:e}: ratio {ratio}"
    );
}

#[test]
fn large_deflection_curvature_obeys_the_elastica_first_integral() {
    // EIθ′(s) = √(2EIP(sin θ_L − sin θ(s))) for a perpendicular tip force P, θ_L the
    // elliptic-integral tip angle; at the clamp (θ = 0) both sides are the reference's alone
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let p = 2.0 * ei;
    let tip = reference::elastica::cantilever_tip_force(1.0, ei, p, 0.0).expect("elastica");
    let s = solved(
        rod,
        ElementModel::Planar,
        100,
        dead(Vector3::new(p, 0.0, 0.0), Vector3::zeros()),
    );
    let base = (2.0 * ei * p * tip.angle.sin()).sqrt();
    let got = s.sections()[0].moment.y;
    assert!(
        (got - base).abs() < 1e-3 * base,
        "clamp moment {got:e}, elastica {base:e}"
    );
    let k = s.sections().len();
    // squared, so that the root's infinite slope at the tip does not magnify θ's O(δ²)
    for w in &s.sections()[1..k - 1] {
        let t = w.frame.rotation * Vector3::z();
        let theta = t.x.atan2(t.z);
        let lhs = w.moment.y.powi(2) / (2.0 * ei * p);
        let rhs = tip.angle.sin() - theta.sin();
        assert!(
            (lhs - rhs).abs() < 1e-3 * tip.angle.sin(),
            "s = {}: M_y²/2EIP = {lhs:e}, sin θ_L − sin θ = {rhs:e}",
            w.arc_length
        );
    }
}

/// max_s |M_y(s) − ρgA(L − s)²/2| / (ρgAL²/2) of a light horizontal cantilever at n.
fn heavy_cantilever_error(n: usize) -> (f64, f64) {
    // gravity along −x on a rod along z: w L³/EI = 1e-6, linear
    let rod = paper_rod(1.0, 1900.0);
    let w = rod.mass_per_length() * 9.81;
    let g = 1e-6 * rod.bending_stiffness_y() / rod.mass_per_length();
    let problem = rodchain::solve::Problem {
        gravity: Vector3::new(-g, 0.0, 0.0),
        ..rodchain::solve::Problem::new(
            rod,
            ElementModel::Planar,
            n,
            dead(Vector3::zeros(), Vector3::zeros()),
        )
    };
    let s = rodchain::solve::solve(&problem, &Default::default(), None).expect("solve");
    let q = rod.mass_per_length() * g;
    let _ = w;
    let (mut moment_err, mut force_err) = (0.0f64, 0.0f64);
    for sec in &s.sections() {
        let arm = 1.0 - sec.arc_length;
        // the weight pulls along −x: M_y = −q(L − s)²/2 (about +y), V_x = −q(L − s)
        moment_err = moment_err.max((sec.moment.y + 0.5 * q * arm * arm).abs() / (0.5 * q));
        force_err = force_err.max((sec.force.x + q * arm).abs() / q);
    }
    (moment_err, force_err)
}

#[test]
fn heavy_cantilever_moment_is_rho_g_a_l_minus_s_squared_over_two() {
    let (m, f) = heavy_cantilever_error(100);
    // lumping each element's weight at its joint misses δ²/8 of the moment there: 1/(4n²)
    assert!(
        m < 1e-3 && m > 0.5 / (4.0 * 100.0f64.powi(2)),
        "moment error {m:e}"
    );
    // half the element's weight at its joint: the shear force is exact (linear in s)
    assert!(f < 1e-6, "shear force error {f:e}");
    let (m2, _) = heavy_cantilever_error(200);
    let ratio = m / m2;
    assert!(
        (3.5..4.5).contains(&ratio),
        "errors {m:e}, {m2:e}: ratio {ratio}"
    );
}

#[test]
fn fixed_guided_limb_carries_its_largest_moment_at_both_ends() {
    // the paper's limb: r = 1 mm, guide at (0.03, 0, 0.075) [m], total length 0.115 m
    let rod = paper_rod(0.1, 0.0);
    let ei = rod.bending_stiffness_y();
    let exact = reference::guided::fixed_guided_through(ei, 0.03, 0.075).expect("fixed-guided");
    let guide = Isometry3::from_parts(
        Translation3::new(0.03, 0.0, 0.075),
        UnitQuaternion::identity(),
    );
    let s = solved(
        rod,
        ElementModel::Planar,
        100,
        TipCondition::Guide {
            world_from_guide: guide,
            total_length: 0.115,
        },
    );
    let (first, last) = (s.sections()[0], s.sections()[s.sections().len() - 1]);
    let m = exact.moment.abs();
    for (end, w) in [("clamp", first), ("guide", last)] {
        assert!(
            (w.moment.y.abs() - m).abs() < 1e-3 * m,
            "{end}: |M_y| = {:e}, closed form {m:e}",
            w.moment.y.abs()
        );
    }
    // antisymmetric: opposite signs at the ends, zero at mid-length, smaller inside
    assert!(first.moment.y * last.moment.y < 0.0);
    let inside = s.sections()[1..s.sections().len() - 1]
        .iter()
        .fold(0.0f64, |a, w| a.max(w.moment.y.abs()));
    assert!(
        inside < m,
        "an interior moment {inside:e} exceeds the ends' {m:e}"
    );
    let peak = peak_stress(&s.sections(), &circle_model()).expect("sections");
    let at_end = peak.section == 0 || peak.section == s.sections().len() - 1;
    assert!(
        at_end,
        "peak at section {} (s = {})",
        peak.section, peak.arc_length
    );
}

#[test]
fn section_moments_are_the_constitutive_laws_in_the_principal_frame() {
    // a spatial load on an anisotropic rod: at every joint, (M_x, M_y, T) = (EI_xx φ_x,
    // EI_yy φ_y, GJ φ_z)/δ up to the O(φ²) between the frames of J_l(φ) and exp(φ̂/2)
    let rod = common::anisotropic_rod();
    let n = 100;
    let tip = dead(
        Vector3::new(0.02, -0.015, 0.01),
        Vector3::new(0.004, 0.003, 0.005),
    );
    let s = solved(
        Rod {
            section: rod.section,
            ..rod
        },
        ElementModel::Thin,
        n,
        tip,
    );
    let delta = rod.length / n as f64;
    let k = [
        rod.bending_stiffness_x(),
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
    ];
    let scale = s
        .sections()
        .iter()
        .fold(0.0f64, |a, w| a.max(w.moment.norm()));
    for (e, w) in s.sections()[1..=n].iter().enumerate() {
        let phi = Vector3::new(s.state.q[3 * e], s.state.q[3 * e + 1], s.state.q[3 * e + 2]);
        let law = Vector3::new(k[0] * phi.x, k[1] * phi.y, k[2] * phi.z) / delta;
        let err = (w.moment - law).norm() / scale;
        assert!(
            err < 10.0 * phi.norm_squared() + 1e-9,
            "joint {e}: {:?} vs {law:?}",
            w.moment
        );
    }
}

/// |σ_vM,max(n) − M(0)r/I| / (M(0)r/I) of the cantilever at α = 2, M(0) = √(2EIP sin θ_L)
/// from the elliptic-integral tip angle (at the clamp the extreme fibres x = ±r carry no
/// shear from the lateral force, and the axial force is zero).
fn peak_stress_error(n: usize) -> f64 {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let p = 2.0 * ei;
    let tip = reference::elastica::cantilever_tip_force(1.0, ei, p, 0.0).expect("elastica");
    let exact = (2.0 * ei * p * tip.angle.sin()).sqrt() * 1e-3 / rod.section.iyy;
    let s = solved(
        rod,
        ElementModel::Planar,
        n,
        dead(Vector3::new(p, 0.0, 0.0), Vector3::zeros()),
    );
    let peak = peak_stress(&s.sections(), &circle_model()).expect("sections");
    assert_eq!(peak.section, 0, "the peak is at the clamp");
    (peak.stress.von_mises - exact).abs() / exact
}

#[test]
fn peak_stress_is_within_1e_3_at_n_100_and_converges_as_one_over_n_squared() {
    let errors = [50, 100, 200].map(peak_stress_error);
    assert!(errors[1] < 1e-3, "σ_vM error {:e} at n = 100", errors[1]);
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (3.5..4.5).contains(&ratio),
            "errors {errors:?}: ratio {ratio}"
        );
    }
}

#[test]
fn a_contact_force_is_among_the_loads_distal_to_the_sections_before_it() {
    // a cantilever (r = 5 mm, aluminium) pushed at its tip towards +x (α = 4) onto a sphere
    // at mid-length (the contact tests' set-up): the sections before the contact carry the tip force and the sphere's,
    // those beyond it the tip force alone (two elements off, as the contact force is spread
    // over the control points of the touching element's curve)
    use rodchain::contact::{Environment, Obstacle};
    let rod = Rod::new(
        1.0,
        rodchain::rod::Section::circle(0.005),
        rodchain::rod::Material {
            density: 0.0,
            ..rodchain::rod::Material::ALUMINIUM
        },
    );
    let p = 4.0 * rod.bending_stiffness_y();
    let problem = rodchain::solve::Problem::new(
        rod,
        ElementModel::Planar,
        50,
        dead(Vector3::new(p, 0.0, 0.0), Vector3::zeros()),
    );
    let sphere = Obstacle::Sphere {
        center: Vector3::new(0.3, 0.0, 0.5),
        radius: 0.245,
    };
    let env = Environment::frictionless(vec![sphere], 0.005);
    let s = rodchain::solve::solve_with_obstacles(&problem, &env, &Default::default(), None)
        .expect("contact solve");
    assert!(!s.contacts.is_empty(), "the rod touches the sphere");
    let total: Vector3<f64> = s.contacts.iter().map(|c| c.force).sum();
    assert!(total.norm() > 0.1 * p, "the sphere carries load: {total:?}");
    let first = s
        .contacts
        .iter()
        .map(|c| c.arc_length)
        .fold(f64::INFINITY, f64::min);
    let last = s.contacts.iter().map(|c| c.arc_length).fold(0.0, f64::max);
    let delta = 1.0 / 50.0;
    let tip = Vector3::new(p, 0.0, 0.0);
    let (mut before, mut beyond) = (0, 0);
    for w in &s.sections() {
        let force = w.frame.rotation * w.force;
        if w.arc_length < first - 2.0 * delta {
            before += 1;
            assert!(
                (force - tip - total).norm() < 1e-9 * p,
                "s = {}: {force:?}",
                w.arc_length
            );
        } else if w.arc_length > last + 2.0 * delta {
            beyond += 1;
            assert!(
                (force - tip).norm() < 1e-9 * p,
                "s = {}: {force:?}",
                w.arc_length
            );
        }
    }
    assert!(
        before > 5 && beyond > 5,
        "{before} sections before, {beyond} beyond"
    );
    let b = &s.solution.base_wrench;
    assert!((s.sections()[0].force + b.force).norm() < 1e-12 * p);
}
