//! The rod against itself (issue 20 item 3): a slackened loop between coaxial clamps whose
//! legs touch, then twisted, keeps its stretches apart and its turns, where without
//! self-contact its legs pass through each other and the twist unwinds by whole turns.
//!
//! The rod of `tests/twist.rs`: L = 1 m, a circle of r = 1 cm, E = 10⁷ Pa, G = E/3,
//! EI = 7.854·10⁻³ N·m², GJ = EI/1.5, thin-extensible, n = 50. The clamps are coaxial
//! (along z), the tip turned by φ about the axis (tilted by 10⁻³ rad so that the buckling
//! has a side) and moved towards the base: the buckled arch closes into a loop whose legs
//! meet near the clamps at an end distance of ~0.18 L. Each stage is solved warm from the
//! last (a gripper closing, then a wrist motor turning).

use nalgebra::Vector3;
use rodchain::contact::Environment;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve, solve_with_obstacles, ContactSolution, ContactState, Problem, Solution, SolveParams,
    Stability, TipCondition, SELF_CONTACT,
};

/// The tube's radius \[m\] (the section's).
pub(crate) const R: f64 = 0.01;

/// The rod of `tests/twist.rs` (module docs).
pub(crate) fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(R),
        material: Material {
            youngs_modulus: 1e7,
            shear_modulus: 1e7 / 3.0,
            density: 0.0,
        },
    }
}

/// Coaxial clamps, the tip at (0, 0, `height`) turned by `phi` about z (tilted by 10⁻³ rad
/// about x, so that the first buckling has a side).
fn clamps(phi: f64, height: f64, n: usize) -> Problem {
    tilted(phi, height, 1e-3, n)
}

/// The same with a tilt `tilt` \[rad\] about x.
fn tilted(phi: f64, height: f64, tilt: f64, n: usize) -> Problem {
    let tip = TipCondition::TurnedPose {
        position: Vector3::new(0.0, 0.0, height),
        rotation_vector: Vector3::new(tilt, 0.0, phi),
    };
    Problem::new(rod(), ElementModel::ThinExtensible, n, tip)
}

/// The least distance between the chords of elements a and b of `shape` by golden-section
/// search on s of the point–segment distance (a convex function of s), independent of the
/// solver's closest points.
fn chord_distance(shape: &[nalgebra::Point3<f64>], a: usize, b: usize) -> f64 {
    let (a0, a1, b0, b1) = (shape[a], shape[a + 1], shape[b], shape[b + 1]);
    let to_b = |s: f64| {
        let x = a0 + (a1 - a0) * s;
        let v = b1 - b0;
        let t = ((x - b0).dot(&v) / v.norm_squared()).clamp(0.0, 1.0);
        (x - (b0 + v * t)).norm()
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..80 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if to_b(c) < to_b(d) {
            hi = d;
        } else {
            lo = c;
        }
    }
    to_b(0.5 * (lo + hi)).min(to_b(0.0)).min(to_b(1.0))
}

/// The least centreline distance of the rod to itself over element pairs at least k = 1 +
/// ⌈πr/δ⌉ apart (the separation rule: nearer pairs are within 2r on any bend of radius r):
/// (distance, a, b).
fn closest_approach(s: &Solution) -> (f64, usize, usize) {
    let n = s.shape.len() - 1;
    let delta = 1.0 / n as f64;
    let k = (1 + (std::f64::consts::PI * R / delta).ceil() as usize).max(2);
    let mut best = (f64::INFINITY, 0, 0);
    for a in 0..n {
        for b in a + k..n {
            let d = chord_distance(&s.shape, a, b);
            if d < best.0 {
                best = (d, a, b);
            }
        }
    }
    best
}

/// The stages: φ = 0.5 rad, the tip moved from 0.99 L to 0.19 L in steps of 0.04 L, then to
/// 0.13 L in steps of 0.002 L (past the legs' first touch the contact force grows by
/// ~0.03 N per step: larger steps leave the Newton iteration too far from the answer),
/// then the twist raised to `last` in steps of 0.25 rad.
fn loop_stages(last: f64) -> Vec<(f64, f64)> {
    let mut stages = vec![(0.5, 0.99)];
    for k in 1..=20 {
        stages.push((0.5, 0.99 - 0.04 * k as f64));
    }
    for k in 1..=30 {
        stages.push((0.5, 0.19 - 0.002 * k as f64));
    }
    let mut phi = 0.5;
    while phi < last - 1e-9 {
        phi += 0.25;
        stages.push((phi, 0.13));
    }
    stages
}

/// Each (φ, height) solved warm from the last (the first by the plain solve), with or
/// without self-contact: the solutions up to the first failure, and its message.
fn staged(
    self_contact: bool,
    stages: &[(f64, f64)],
    n: usize,
) -> (Vec<(f64, f64, ContactSolution)>, Option<String>) {
    let env = Environment::frictionless(Vec::new(), R).with_self_contact(self_contact);
    let params = SolveParams::default();
    let (phi0, h0) = stages[0];
    let first = solve(&clamps(phi0, h0, n), &params, None).expect("the first stage");
    let mut warm = ContactState::unloaded(first.state.clone());
    let mut out = Vec::new();
    for &(phi, h) in &stages[1..] {
        match solve_with_obstacles(&clamps(phi, h, n), &env, &params, Some(&warm)) {
            Ok(s) => {
                warm = s.state.clone();
                out.push((phi, h, s));
            }
            Err(e) => return (out, Some(format!("φ = {phi}, height {h}: {e}"))),
        }
    }
    (out, None)
}

fn report(on: bool, phi: f64, h: f64, s: &ContactSolution) {
    let (d, a, b) = closest_approach(&s.solution);
    let tw = s.solution.twisting();
    let own = s
        .contacts
        .iter()
        .filter(|c| c.obstacle == SELF_CONTACT)
        .count();
    println!(
        "self-contact {on}: φ = {phi:5.2}, height {h:.3}: Lk {:8.4} (Tw {:8.4} + Wr {:7.4}), closest {:.5} m ({a}, {b}), {own} self contacts, {} iterations, {:?}",
        tw.linking, tw.twist, tw.writhe, d, s.solution.report.iterations, s.solution.report.stability
    );
}

#[test]
fn a_slackened_twisted_loop_keeps_itself_apart_and_its_turns_with_self_contact() {
    // to φ = 8 rad: past 6.5 rad, where the loop without self-contact unwinds by 4π
    let stages = loop_stages(8.0);
    let (path, failure) = staged(true, &stages, 50);
    for (phi, h, s) in &path {
        report(true, *phi, *h, s);
    }
    assert!(failure.is_none(), "{failure:?}");
    assert_eq!(path.len(), stages.len() - 1);
    let floor = 2.0 * R - 0.01 * R;
    let mut touching = 0;
    for (phi, h, s) in &path {
        // the no-penetration claim: every pair of elements past the separation ≥ 2r − 1 % r
        // (the solver's tolerance: `contact::allowed_depth`, 1 % of r + 1e-6 L)
        let (d, a, b) = closest_approach(&s.solution);
        assert!(
            d >= floor - 1e-6,
            "φ = {phi}, h = {h}: ({a}, {b}) {d} m apart"
        );
        // the turns asked for are kept: Lk = φ within the discrete Călugăreanu error
        // (~1e-2 rad on this loop), far below the 4π of a pass through itself
        let lk = s.solution.twisting().linking;
        assert!((lk - phi).abs() < 2e-2, "φ = {phi}, h = {h}: Lk {lk}");
        // the verdict is reported (stable up to ~6.3 rad, then unstable: the loop's own
        // buckling, the one branch followed)
        assert!(
            !matches!(s.solution.report.stability, Stability::NotAssessed(_)),
            "{:?}",
            s.solution.report.stability
        );
        // balance: base + tip + Σ contacts = 0; the self forces cancel in Σ (each pair
        // listed from both sides, equal and opposite on one line)
        let own: Vec<_> = s
            .contacts
            .iter()
            .filter(|c| c.obstacle == SELF_CONTACT)
            .collect();
        touching += usize::from(!own.is_empty());
        let sum: Vector3<f64> = own.iter().map(|c| c.force).sum();
        let moment: Vector3<f64> = own.iter().map(|c| c.rod_point.cross(&c.force)).sum();
        let scale = own.iter().map(|c| c.force.norm()).fold(1e-3, f64::max);
        assert!(sum.norm() < 1e-12 * scale && moment.norm() < 1e-12 * scale);
        for c in &own {
            let partner = c.partner.expect("a self contact names its partner");
            assert!(partner.element.abs_diff(c.element) >= 3, "{c:?}");
        }
        let total = s.total_contact_wrench();
        let (base, tip) = (s.solution.base_wrench, s.solution.tip_wrench);
        let tip_x = s.solution.tip.translation.vector;
        let f = base.force + tip.force + total.force;
        let m = base.moment + tip.moment + tip_x.cross(&tip.force) + total.moment;
        let load = tip.force.norm().max(scale);
        assert!(f.norm() < 1e-9 * load, "forces {f}");
        assert!(m.norm() < 1e-9 * load, "moments {m}");
    }
    // the legs do touch: from ~0.18 L on (25 stages), and through the whole twist (30)
    assert!(touching >= 50, "{touching} states in self-contact");
    let last = &path.last().expect("states").2;
    assert!(last.contacts.iter().any(|c| c.obstacle == SELF_CONTACT));
}

#[test]
fn without_self_contact_the_same_loop_passes_through_itself_and_unwinds() {
    // the claim above can fail: the same stages without self-contact cross the legs (the
    // loop at 0.13 L has them 2r − 1.3 cm apart) and lose two turns of linking by φ = 8
    let stages = loop_stages(8.0);
    let (path, failure) = staged(false, &stages, 50);
    if let Some(f) = &failure {
        println!("{f}");
    }
    let floor = 2.0 * R - 0.01 * R;
    let crossed = path
        .iter()
        .map(|(phi, h, s)| (*phi, *h, closest_approach(&s.solution).0))
        .min_by(|a, b| a.2.total_cmp(&b.2));
    let unwound = path
        .iter()
        .find(|(phi, _, s)| (s.solution.twisting().linking - phi).abs() > std::f64::consts::PI);
    if let Some((phi, h, s)) = unwound {
        report(false, *phi, *h, s);
    }
    println!("deepest: {crossed:?}");
    assert!(
        crossed.is_some_and(|c| c.2 < floor - 0.5 * R),
        "{crossed:?}"
    );
    assert!(
        unwound.is_some(),
        "the twist kept its turns without self-contact"
    );
}

#[test]
fn the_case_field_turns_self_contact_on_and_names_bad_input() {
    use rodchain::case::{parse, solve_case, validate, CaseOutput};
    let case = |extra: &str| {
        format!(
            r#"{{
            "rod": {{ "length": 1.0, "section": {{ "circle": {{ "radius": 0.01 }} }},
                     "youngs_modulus": 1.0e7, "shear_modulus": 3.3333333333333333e6 {extra} }},
            "segments": 20, "model": "thin-extensible", "self_contact": true,
            "tip": {{ "load": {{ "force": [0.001, 0, 0] }} }}
        }}"#
        )
    };
    // a rod that does not come near itself: converged, no contacts listed
    let valid = validate(&parse(&case(""), "self").unwrap()).unwrap();
    assert!(valid.environment.self_contact && valid.environment.obstacles.is_empty());
    assert_eq!(valid.environment.radius, 0.01);
    let output = CaseOutput::of(&solve_case(&valid, &SolveParams::default()));
    assert_eq!(output.status, "converged", "{:?}", output.message);
    assert_eq!(output.contacts.as_deref().map(<[_]>::len), Some(0));
    // no tube to keep apart: refused, naming the field
    let Err(err) = validate(&parse(&case(r#", "contact_radius": 0.0"#), "self").unwrap()) else {
        panic!("a zero contact radius with self_contact was accepted");
    };
    assert!(err.to_string().contains("rod.contact_radius"), "{err}");
}
