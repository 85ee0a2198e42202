//! Twisted clamps (issue 20): a target given with its turns (`TipCondition::TurnedPose`) is
//! never silently reduced by whole turns.
//!
//! The rod: L = 1 m, a circle of r = 1 cm, E = 10⁷ Pa, G = E/3 (ν = ½, a rubber rod):
//! EI = Eπr⁴/4 = 7.854·10⁻³ N·m², GJ = G·πr⁴/2 = EI/1.5, EA = 3141.6 N. Between coaxial
//! clamps at the base and at (0, 0, L(1 + T/EA)), turned by φ about the axis, the straight rod
//! carries the uniform torsion M_z = GJφ/L and the tension T, and is an equilibrium at every
//! φ; Greenhill's critical twist (below) bounds where it is stable: φ_c = 13.48 rad at T = 0,
//! 21.2 rad at T = 3 N.

use nalgebra::{DVector, Vector3};
use rodchain::case::run::turns_warning;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, Problem, Solution, SolveError, SolveParams, State, TipCondition};

fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(0.01),
        material: Material {
            youngs_modulus: 1e7,
            shear_modulus: 1e7 / 3.0,
            density: 0.0,
        },
    }
}

/// Coaxial clamps `phi` \[rad\] apart about the axis, the tip stretched to carry `tension`
/// \[N\] straight, the rotation vector tilted by `tilt` \[rad\] about x.
fn clamps(phi: f64, tension: f64, tilt: f64, n: usize) -> Problem {
    let r = rod();
    let stretch = 1.0 + tension / r.axial_stiffness();
    let tip = TipCondition::TurnedPose {
        position: Vector3::new(0.0, 0.0, r.length * stretch),
        rotation_vector: Vector3::new(tilt, 0.0, phi),
    };
    Problem::new(r, ElementModel::ThinExtensible, n, tip)
}

/// The largest distance of the centreline from the clamps' axis \[m\].
fn excursion(s: &Solution) -> f64 {
    s.shape.iter().map(|p| p.x.hypot(p.y)).fold(0.0, f64::max)
}

/// Greenhill's critical twist of a straight rod between clamps under tension T, from the
/// linearised Kirchhoff equations EI w'''' − iM w''' − T w'' = 0 (w = x + iy, M the twisting
/// moment) with w = w' = 0 at both ends: w = A + Bs + C e^{ik₁s} + D e^{ik₂s},
/// k₁,₂ = (M ± √(M² − 4EIT))/2EI, whose determinant vanishes where
///
///   2ν (cos ν − cos μ) = t sin ν,  μ = ML/2EI,  t = TL²/EI,  ν = √(μ² − t)
///
/// (ν imaginary: 2|ν|(cosh|ν| − cos μ) = t sinh|ν|); at t = 0 it reduces to tan μ = μ,
/// ML/EI = 8.9868, the twisted shaft with built-in ends (M_cr = 2.86π EI/L: Timoshenko and
/// Gere, *Theory of Elastic Stability*, 2nd ed., 1961, buckling of shafts). The smallest root
/// μ_c gives φ_c = 2μ_c EI/GJ.
fn greenhill(tension: f64) -> f64 {
    let r = rod();
    let (ei, gj, l) = (r.bending_stiffness_x(), r.torsional_stiffness(), r.length);
    let t = tension * l * l / ei;
    let f = |mu: f64| {
        if t == 0.0 {
            return mu.tan() - mu;
        }
        let n2 = mu * mu - t;
        if n2 >= 0.0 {
            let nu = n2.sqrt();
            2.0 * nu * (nu.cos() - mu.cos()) - t * nu.sin()
        } else {
            let nu = (-n2).sqrt();
            2.0 * nu * (nu.cosh() - mu.cos()) - t * nu.sinh()
        }
    };
    // the first sign change above μ = max(√t, π) (tan μ = μ has its first root past π)
    let (mut a, step) = (t.sqrt().max(std::f64::consts::PI) + 1e-6, 1e-3);
    while f(a).signum() == f(a + step).signum() || (t == 0.0 && (a + step).cos().abs() < 1e-2) {
        a += step;
        assert!(a < 1e3, "no critical twist found");
    }
    let mut b = a + step;
    for _ in 0..60 {
        let c = 0.5 * (a + b);
        if f(a).signum() == f(c).signum() {
            a = c;
        } else {
            b = c;
        }
    }
    2.0 * 0.5 * (a + b) * ei / (gj * l) * l
}

#[test]
fn the_closed_form_reduces_to_timoshenkos_built_in_shaft() {
    let r = rod();
    let (ei, gj) = (r.bending_stiffness_x(), r.torsional_stiffness());
    // M_c L/EI = 2μ_c with tan μ_c = μ_c, μ_c = 4.493409
    let m = greenhill(0.0) * gj / ei;
    assert!((m - 8.986818).abs() < 1e-5, "{m}");
    // a small tension approaches it continuously
    let m_small = greenhill(1e-6) * gj / ei;
    assert!((m_small - m).abs() < 1e-3, "{m_small} vs {m}");
    // the infinite rod's M² = 4EIT bounds it from below at high tension
    let t = 30.0;
    let bound = 2.0 * (ei * t).sqrt() / gj;
    assert!(greenhill(t) > bound, "{} vs {bound}", greenhill(t));
}

#[test]
fn below_the_critical_twist_the_clamps_keep_every_turn() {
    let gj = rod().torsional_stiffness();
    // (φ, T): 5–30 rad, each below φ_c(T)
    for (phi, tension) in [(5.0, 0.0), (13.0, 0.0), (20.0, 3.0), (30.0, 8.0)] {
        assert!(phi < greenhill(tension), "{phi} is past φ_c({tension})");
        for tilt in [0.0, 1e-5] {
            let s = solve(
                &clamps(phi, tension, tilt, 50),
                &SolveParams::default(),
                None,
            )
            .unwrap_or_else(|e| panic!("φ = {phi}, T = {tension}, tilt {tilt}: {e}"));
            let found = s.twisting();
            println!(
                "φ = {phi:5.2} rad, T = {tension} N, tilt {tilt:e}: twist {:.9}, writhe {:.1e}, M_z/(GJφ/L) − 1 = {:.1e}, {:?}",
                found.twist,
                found.writhe,
                s.tip_wrench.moment.z / (gj * phi) - 1.0,
                s.report.stability
            );
            assert!(
                s.report.stability.is_stable_or_neutral(),
                "{:?}",
                s.report.stability
            );
            // the straight rod's joint torsions sum to the tip's turn exactly; the tilt
            // moves the state by O(1e-5) and the twist by O(1e-10)
            assert!(
                (found.twist - phi).abs() < 1e-6 * phi,
                "twist {}",
                found.twist
            );
            assert!((found.linking - phi).abs() < 1e-6 * phi);
            // uniform torsion GJφ/L (the discrete torsion is exact on a straight rod)
            let m = s.tip_wrench.moment.z;
            assert!((m - gj * phi).abs() < 1e-6 * gj * phi, "M_z {m}");
            assert!(excursion(&s) < 1e-5, "bent by {}", excursion(&s));
        }
    }
}

#[test]
fn past_the_critical_twist_the_rod_buckles_with_its_turns() {
    for (phi, tilt) in [
        (15.0, 0.0),
        (15.0, 1e-5),
        (19.08, 0.0),
        (19.08, 1e-5),
        (25.0, 0.0),
    ] {
        assert!(phi > greenhill(0.0));
        let s = solve(&clamps(phi, 0.0, tilt, 50), &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("φ = {phi}, tilt {tilt}: {e}"));
        let found = s.twisting();
        println!(
            "φ = {phi:5.2} rad, tilt {tilt:e}: twist {:.5}, writhe {:.5}, linking {:.6}, off the axis {:.2e} m, {} iterations, {:?}",
            found.twist, found.writhe, found.linking, excursion(&s), s.report.iterations, s.report.stability
        );
        // buckled: off the axis by millimetres (the end distance held: the rod must stretch
        // to bend), part of the twist moved into writhe, the linking kept (its discrete
        // Călugăreanu error is ~1e-4 rad here); the straight state is unstable
        assert!(excursion(&s) > 1e-3, "straight: {}", excursion(&s));
        assert!(found.writhe > 1e-4);
        assert!(
            (found.linking - phi).abs() < 1e-2,
            "linking {}",
            found.linking
        );
        // stable, or neutral about the clamps' axis (a round rod between coaxial clamps
        // turns about it freely: the held tip's Schur complement is singular, and the
        // stability is reported as not assessed, with why)
        assert!(s
            .report
            .stability
            .min_eigenvalue()
            .is_none_or(|v| v > -1e-9));
    }
}

/// Far past the critical twist with a tilt the way from the straight rod may not reach the
/// buckled state within the iteration budget (measured: φ = 25 rad, tilt 1e-5, n = 50 spends
/// its 400 iterations and ends `unstable` with the straight state). It then says so (an
/// error, or `unstable`): what it never does is return a state with fewer turns.
#[test]
fn far_past_the_critical_twist_a_tilted_target_is_never_silently_reduced() {
    let phi = 25.0;
    let solution = match solve(&clamps(phi, 0.0, 1e-5, 50), &SolveParams::default(), None) {
        Ok(s) => s,
        Err(SolveError::Unstable { solution, .. }) => *solution,
        Err(e) => {
            println!("φ = {phi}, tilt 1e-5: {e}");
            return;
        }
    };
    let found = solution.twisting();
    println!(
        "φ = {phi}, tilt 1e-5: {found:?}, {} iterations, {:?}",
        solution.report.iterations, solution.report.stability
    );
    assert!((found.linking - phi).abs() < 1e-2, "{found:?}");
}

/// The straight rod turned by φ and stretched to carry T: the warm start whose stability
/// the solve judges (a warm start that is already an equilibrium takes no step).
fn straight(problem: &Problem, phi: f64, tension: f64) -> State {
    let (n, d) = (problem.segments, problem.model.dofs());
    let mut q = DVector::zeros(n * d);
    for e in 0..n {
        q[e * d + 2] = phi / n as f64;
        q[e * d + 3] = tension / problem.rod.axial_stiffness();
    }
    let mut state = State::default();
    state.q = q;
    state.length = problem.rod.length;
    state
}

/// Whether the straight rod twisted by φ under T is judged stable at n = 100.
fn straight_is_stable(phi: f64, tension: f64) -> bool {
    let params = SolveParams {
        seek_stable_branch: false,
        ..SolveParams::default()
    };
    let problem = clamps(phi, tension, 0.0, 100);
    let warm = straight(&problem, phi, tension);
    match solve(&problem, &params, Some(&warm)) {
        Ok(s) => {
            assert!(excursion(&s) < 1e-9 && (s.twisting().twist - phi).abs() < 1e-9);
            s.report.stability.is_stable_or_neutral()
        }
        Err(SolveError::Unstable { solution, .. }) => {
            assert!((solution.twisting().twist - phi).abs() < 1e-9);
            false
        }
        Err(e) => panic!("φ = {phi}, T = {tension}: {e}"),
    }
}

#[test]
fn greenhills_critical_twist_with_tension_within_one_per_cent_at_n_100() {
    for tension in [0.0, 3.0, 10.0] {
        let critical = greenhill(tension);
        assert!(
            straight_is_stable(0.99 * critical, tension),
            "T = {tension}"
        );
        assert!(
            !straight_is_stable(1.01 * critical, tension),
            "T = {tension}"
        );
        // the solver's own critical twist, by bisection on its verdict
        let (mut a, mut b) = (0.99 * critical, 1.01 * critical);
        for _ in 0..8 {
            let c = 0.5 * (a + b);
            if straight_is_stable(c, tension) {
                a = c;
            } else {
                b = c;
            }
        }
        println!(
            "T = {tension:4} N: φ_c = {critical:.4} rad (closed form), n = 100: {:.4} rad ({:+.2e})",
            0.5 * (a + b),
            0.5 * (a + b) / critical - 1.0
        );
    }
}

#[test]
fn a_lost_turn_is_warned_about() {
    let phi = 10.0;
    let s = solve(&clamps(phi, 0.0, 0.0, 20), &SolveParams::default(), None).unwrap();
    assert_eq!(turns_warning(&clamps(phi, 0.0, 0.0, 20), &s), None);
    // the same state, asked with two more turns (what a pass through itself drops): 4π off
    let asked = clamps(phi + 4.0 * std::f64::consts::PI, 0.0, 0.0, 20);
    let warning = turns_warning(&asked, &s).expect("a warning");
    assert!(warning.contains("turns were lost"), "{warning}");
    // within π of the asked turns is no warning
    let near = clamps(phi + 3.0, 0.0, 0.0, 20);
    assert_eq!(turns_warning(&near, &s), None);
}

#[test]
fn the_case_output_prints_the_twist_found() {
    use rodchain::case::{parse, solve_case, validate, CaseOutput};
    // the issue's case: 15 rad with 1e-5 rad of tilt, past the critical twist (13.48 rad)
    let text = r#"{
        "rod": { "length": 1.0, "section": { "circle": { "radius": 0.01 } },
                 "youngs_modulus": 1.0e7, "shear_modulus": 3.3333333333333333e6 },
        "segments": 50, "model": "thin-extensible",
        "tip": { "pose": { "position": [0, 0, 1.0], "rotation_vector": [1e-5, 0, 15.0] } }
    }"#;
    let case = validate(&parse(text, "twisted").unwrap()).unwrap();
    let output = CaseOutput::of(&solve_case(&case, &SolveParams::default()));
    assert_eq!(output.status, "converged", "{:?}", output.message);
    let twist = output.twist.expect("a twist field");
    // the buckled state keeps the linking (Lk = φ, its discrete error ~1e-4 rad), part of it
    // in writhe, and nothing is warned about
    assert!((twist.linking - 15.0).abs() < 1e-2, "{twist:?}");
    assert!((twist.twist + twist.writhe - twist.linking).abs() < 1e-12);
    assert!(twist.writhe > 1e-4, "{twist:?}");
    assert!(output.warnings.is_empty(), "{:?}", output.warnings);
}

#[test]
fn a_warm_start_turned_by_more_than_half_a_turn_keeps_the_turns_between() {
    let gj = rod().torsional_stiffness();
    let from = solve(&clamps(5.0, 0.0, 1e-5, 50), &SolveParams::default(), None).unwrap();
    // 7 rad further (more than π: the shortest rotation would be 7 − 2π = 0.72 rad), and back
    for phi in [12.0, 1.0] {
        let s = solve(
            &clamps(phi, 0.0, 1e-5, 50),
            &SolveParams::default(),
            Some(&from.state),
        )
        .unwrap_or_else(|e| panic!("{phi}: {e}"));
        assert!(!s.report.warm_start_lost, "{phi}: the warm start was lost");
        let found = s.twisting();
        assert!((found.twist - phi).abs() < 1e-6 * phi, "{phi}: {found:?}");
        let m = s.tip_wrench.moment.z;
        assert!((m - gj * phi).abs() < 1e-6 * gj * phi, "{phi}: M_z {m}");
    }
}
