//! Damped Newton iterations with a merit-function line search, wrapped in adaptive
//! continuation of the load or target \[design §7\]; the public entry point [`solve`].

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3, Vector6};

use super::error::SolveError;
use super::loads::Loads;
use super::params::SolveParams;
use super::problem::{LoadFrame, Problem, TipCondition};
use super::report::{Report, Solution, Stability, State};
use super::stability::{assess, Assessment};
use super::system::{advance, Eval, Kind, System, Target};
use crate::math::Wrench;

/// Why one Newton run stopped without converging.
struct Failure {
    iterations: usize,
    residual: f64,
    reason: String,
}

/// A converged Newton run.
struct Converged {
    state: State,
    iterations: usize,
    history: Vec<f64>,
    residual: f64,
}

/// Newton's method on `system` at continuation parameter λ from `start`.
fn newton(
    system: &System,
    lambda: f64,
    start: State,
    params: &SolveParams,
) -> Result<Converged, Failure> {
    let mut x = start;
    let mut ev = system.eval(&x, lambda);
    let mut history = vec![ev.norm];
    for iteration in 0..=params.max_iterations {
        if ev.norm <= params.tolerance {
            return Ok(Converged {
                state: x,
                iterations: iteration,
                history,
                residual: ev.norm,
            });
        }
        if iteration == params.max_iterations {
            break;
        }
        let dx = system.step(&x, &ev, lambda).map_err(|e| Failure {
            iterations: iteration,
            residual: ev.norm,
            reason: e.to_string(),
        })?;
        let mut alpha = system.step_cap(&x, &dx, params.max_joint_step);
        let merit = ev.merit();
        let mut accepted: Option<(State, Eval)> = None;
        for _ in 0..12 {
            let trial = advance(&x, &dx, alpha);
            let te = system.eval(&trial, lambda);
            // Armijo on ½‖r‖²: the Newton direction has slope −2·merit.
            if te.norm.is_finite() && te.merit() <= (1.0 - 1e-4 * alpha) * merit {
                accepted = Some((trial, te));
                break;
            }
            alpha *= 0.5;
        }
        let Some((trial, te)) = accepted else {
            return Err(Failure {
                iterations: iteration + 1,
                residual: ev.norm,
                reason: "the line search found no decrease of the residual".into(),
            });
        };
        x = trial;
        ev = te;
        history.push(ev.norm);
    }
    Err(Failure {
        iterations: params.max_iterations,
        residual: ev.norm,
        reason: format!("no convergence in {} iterations", params.max_iterations),
    })
}

/// Continuation from the straight rod: λ grows from 0 to 1, doubling its step after an
/// easy success and dividing it by four after a failure; each step starts from the secant
/// prediction through the last two equilibria.
///
/// A held tip starts with λ = 1/8, where its continuation spring is 7× softer than the rod.
/// A step whose equilibrium lies farther from the prediction than
/// [`SolveParams::max_continuation_jump`] is retried with a smaller step: Newton may have
/// jumped to another branch (an inclined compressive load has several).
fn continuation(
    system: &System,
    params: &SolveParams,
    total: &mut usize,
) -> Result<(Converged, usize), SolveError> {
    let mut x = system.cold_start();
    let mut previous: Option<(f64, State)> = None;
    let first = if matches!(system.kind, Kind::Load) {
        1.0
    } else {
        0.125
    };
    let (mut lambda, mut step, mut steps) = (0.0_f64, first, 0usize);
    let mut last = None;
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let start = match &previous {
            Some((lp, xp)) if lambda > *lp => {
                advance(&x, &difference(&x, xp), (target - lambda) / (lambda - lp))
            }
            _ => x.clone(),
        };
        let predicted = system.tip_of(&start);
        match newton(system, target, start, params) {
            Ok(c)
                if step > 1.0 / 64.0
                    && system
                        .tip_of(&c.state)
                        .distance(&predicted, system.rod.length)
                        > params.max_continuation_jump =>
            {
                // converged, but far from the prediction: perhaps on another branch
                *total += c.iterations;
                step *= 0.25;
            }
            Ok(c) => {
                *total += c.iterations;
                steps += 1;
                if c.iterations <= 6 {
                    step *= 2.0;
                }
                previous = Some((lambda, x));
                lambda = target;
                x = c.state.clone();
                last = Some(c);
            }
            Err(f) => {
                *total += f.iterations;
                step *= 0.25;
                if step < params.min_continuation_step {
                    return Err(SolveError::Diverged {
                        iterations: *total,
                        residual: f.residual,
                        load_fraction: lambda,
                        reason: f.reason,
                    });
                }
            }
        }
    }
    last.map(|c| (c, steps))
        .ok_or_else(|| SolveError::Diverged {
            iterations: *total,
            residual: f64::NAN,
            load_fraction: 0.0,
            reason: "no continuation step was taken".into(),
        })
}

/// a − b.
fn difference(a: &State, b: &State) -> State {
    State {
        q: &a.q - &b.q,
        reaction: a.reaction - b.reaction,
        length: a.length - b.length,
    }
}

fn target_of(pose: &Isometry3<f64>) -> Target {
    Target {
        rotation: pose.rotation.to_rotation_matrix().into_inner(),
        position: pose.translation.vector,
    }
}

/// Checks the problem's fields and puts it in the base frame.
fn system_of(problem: &Problem, params: &SolveParams) -> Result<System, SolveError> {
    let invalid =
        |field: &'static str, message: String| Err(SolveError::Invalid { field, message });
    let rod = &problem.rod;
    if problem.segments == 0 {
        return invalid("segments", "must be at least 1".into());
    }
    let positive = [
        ("rod.length", rod.length),
        ("rod.youngs_modulus", rod.material.youngs_modulus),
        ("rod.shear_modulus", rod.material.shear_modulus),
        ("rod.section.area", rod.section.area),
        ("rod.section.ixx", rod.section.ixx),
        ("rod.section.iyy", rod.section.iyy),
        ("rod.section.izz", rod.section.izz),
    ];
    for (field, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return invalid(
                field,
                format!("must be a positive finite number, got {value}"),
            );
        }
    }
    if !(rod.material.density.is_finite() && rod.material.density >= 0.0) {
        return invalid(
            "rod.density",
            format!(
                "must be a non-negative finite number, got {}",
                rod.material.density
            ),
        );
    }
    let base_from_world = problem.world_from_base.inverse();
    let gravity = base_from_world.rotation * problem.gravity;
    let mut loads = Loads {
        gravity,
        mass_per_length: rod.mass_per_length(),
        ..Loads::default()
    };
    let reach = |extensible: bool| {
        rod.length
            * if extensible {
                1.0 + params.max_axial_strain
            } else {
                1.0
            }
    };
    let check_reach = |p: &Vector3<f64>, reach: f64| {
        let distance = p.norm();
        if distance > reach {
            Err(SolveError::Unreachable { distance, reach })
        } else {
            Ok(())
        }
    };
    if problem.tip.holds_position()
        && !matches!(problem.tip, TipCondition::Guide { .. })
        && !problem.model.is_extensible()
    {
        return invalid(
            "model",
            format!(
                "the {} model cannot stretch, so a held tip position makes the straight rod singular; use an extensible model (planar-extensible, thin-extensible, full or auto)",
                problem.model
            ),
        );
    }
    let kind = match &problem.tip {
        TipCondition::Load { wrench, frame } => {
            match frame {
                LoadFrame::World => {
                    loads.tip_force = base_from_world.rotation * wrench.force;
                    loads.tip_couple = base_from_world.rotation * wrench.moment;
                }
                LoadFrame::Tip => loads.follower = *wrench,
            }
            Kind::Load
        }
        TipCondition::Pose(pose) => {
            let t = target_of(&(base_from_world * pose));
            check_reach(&t.position, reach(problem.model.is_extensible()))?;
            Kind::Pose(t)
        }
        TipCondition::Pin(p) => {
            let local = base_from_world * Point3::from(*p);
            check_reach(&local.coords, reach(problem.model.is_extensible()))?;
            Kind::Pin(local.coords)
        }
        TipCondition::Guide {
            world_from_guide,
            total_length,
        } => {
            if !(total_length.is_finite() && *total_length > 0.0) {
                return invalid(
                    "tip.guide.total_length",
                    format!("must be a positive finite number, got {total_length}"),
                );
            }
            let t = target_of(&(base_from_world * world_from_guide));
            check_reach(&t.position, *total_length)?;
            Kind::Guide(t, *total_length)
        }
    };
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if ![
        loads.tip_force,
        loads.tip_couple,
        loads.follower.force,
        loads.follower.moment,
        loads.gravity,
    ]
    .iter()
    .all(finite)
    {
        return invalid("tip.load", "loads and gravity must be finite".into());
    }
    Ok(System {
        rod: *rod,
        model: problem.model,
        segments: problem.segments,
        loads,
        kind,
        solver: params.linear_solver,
    })
}

/// Solves one equilibrium problem.
///
/// With `warm` (a previous [`State`] of a problem of the same model and n), Newton starts
/// there and goes straight for the target; only if that fails does it fall back to
/// continuation from the straight rod. A failed solve returns an error and changes nothing.
///
/// ```
/// use rodchain::math::Wrench;
/// use rodchain::rod::{ElementModel, Material, Rod, Section};
/// use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};
/// use nalgebra::Vector3;
///
/// let rod = Rod {
///     length: 1.0,
///     section: Section::circle(1e-3),
///     material: Material { youngs_modulus: 56e9, shear_modulus: 21.5e9, density: 0.0 },
/// };
/// let ei = rod.bending_stiffness_y();
/// let load = 1e-3 * ei; // α = PL²/EI = 1e-3: the linear regime
/// let tip = TipCondition::Load {
///     wrench: Wrench::new(Vector3::zeros(), Vector3::new(load, 0.0, 0.0)),
///     frame: LoadFrame::World,
/// };
/// let solution = solve(&Problem::new(rod, ElementModel::Planar, 50, tip), &SolveParams::default(), None).unwrap();
/// let expected = load / (3.0 * ei); // δ = PL³/3EI
/// assert!((solution.tip.translation.x - expected).abs() < 1e-3 * expected);
/// ```
pub fn solve(
    problem: &Problem,
    params: &SolveParams,
    warm: Option<&State>,
) -> Result<Solution, SolveError> {
    let system = system_of(problem, params)?;
    let mut total = 0;
    let n = system.chain(system.rod.length).num_coordinates();
    let direct = warm
        .filter(|w| w.q.len() == n && w.length > 0.0)
        .and_then(|w| match newton(&system, 1.0, w.clone(), params) {
            Ok(c) => Some(c),
            Err(f) => {
                total += f.iterations;
                None
            }
        });
    let (converged, steps) = match direct {
        Some(c) => (c, 1),
        None => continuation(&system, params, &mut total)?,
    };
    total += converged.iterations;
    finish(problem, &system, params, converged, steps, total)
}

/// Checks the converged state, assesses stability (seeking a stable branch if asked) and
/// expresses the results in W.
fn finish(
    problem: &Problem,
    system: &System,
    params: &SolveParams,
    mut converged: Converged,
    steps: usize,
    mut total: usize,
) -> Result<Solution, SolveError> {
    if let Kind::Guide(t, total_length) = system.kind {
        let l = converged.state.length;
        if l > total_length * (1.0 + 1e-12) || l <= 0.0 {
            return Err(SolveError::Unreachable {
                distance: t.position.norm(),
                reach: total_length,
            });
        }
    }
    let mut assessment = assess(system, &converged.state, params);
    let mut searched = false;
    if let (Stability::Unstable { .. }, Some(direction)) =
        (&assessment.stability, assessment.direction.clone())
    {
        if params.seek_stable_branch {
            searched = true;
            let scale = direction.amax().max(f64::MIN_POSITIVE);
            'search: for amplitude in [0.05, 0.2, 0.6] {
                for sign in [1.0, -1.0] {
                    let mut start = converged.state.clone();
                    start.q += &direction * (sign * amplitude / scale);
                    if let Ok(c) = newton(system, 1.0, start, params) {
                        total += c.iterations;
                        let a: Assessment = assess(system, &c.state, params);
                        if matches!(a.stability, Stability::Stable { .. }) {
                            converged = c;
                            assessment = a;
                            break 'search;
                        }
                    }
                }
            }
        }
    }
    let stiffness = if params.tip_stiffness {
        system.tip_stiffness(&converged.state)
    } else {
        None
    };
    let report = Report {
        iterations: total,
        continuation_steps: steps,
        residual: converged.residual,
        residual_history: converged.history,
        stability: assessment.stability.clone(),
        stable_branch_search: searched,
    };
    let solution = express(problem, system, &converged.state, report, stiffness);
    if !solution.is_finite() {
        return Err(SolveError::Diverged {
            iterations: total,
            residual: f64::NAN,
            load_fraction: 1.0,
            reason: "the result is not finite".into(),
        });
    }
    match assessment.stability {
        Stability::Unstable { min_eigenvalue, .. } => Err(SolveError::Unstable {
            min_eigenvalue,
            solution: Box::new(solution),
        }),
        _ => Ok(solution),
    }
}

/// The results in W.
fn express(
    problem: &Problem,
    system: &System,
    x: &State,
    report: Report,
    stiffness: Option<nalgebra::Matrix6<f64>>,
) -> Solution {
    let wb = problem.world_from_base;
    let ev = system.eval(x, 1.0);
    let tip_b = ev.kin.tip;
    let p = tip_b.position;
    // the tip wrench in B: force and moment about the tip point
    let (force_b, moment_b) = match system.kind {
        Kind::Load => {
            let l = &system.loads;
            let f = l.tip_force + tip_b.rotation * l.follower.force;
            let m = l.tip_couple + tip_b.rotation * l.follower.moment;
            (f, m)
        }
        Kind::Pin(_) => (x.reaction.fixed_rows::<3>(3).into(), Vector3::zeros()),
        Kind::Pose(_) | Kind::Guide(..) => {
            let w = Wrench::from_vector(&x.reaction);
            (w.force, w.moment_about(&p))
        }
    };
    let tip_spatial = Wrench::at_point(force_b, moment_b, &p).as_vector();
    let weight_b: Vector6<f64> = ev.load_state.total_weight(&ev.kin, &system.loads.gravity);
    let base_b = -(tip_spatial + weight_b);
    let rot = |v: Vector3<f64>| wb.rotation * v;
    let to_world = |w: &Vector6<f64>| {
        let w = Wrench::from_vector(w);
        Wrench::new(rot(w.moment), rot(w.force))
    };
    let end = match (problem.tip, system.kind) {
        (
            TipCondition::Guide {
                world_from_guide,
                total_length,
            },
            _,
        ) => Some(world_from_guide * Translation3::new(0.0, 0.0, total_length - x.length)),
        _ => None,
    };
    let tip_iso = Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
            tip_b.rotation,
        )),
    );
    Solution {
        state: x.clone(),
        chain: ev.chain,
        tip: wb * tip_iso,
        tip_wrench: Wrench::new(rot(moment_b), rot(force_b)),
        base_wrench: to_world(&base_b),
        weight: to_world(&weight_b),
        shape: ev.kin.shape.iter().map(|s| wb * Point3::from(*s)).collect(),
        end,
        tip_stiffness: stiffness.map(|k| stiffness_at_tip(&k, &p, &force_b, &wb)),
        report,
    }
}

impl Solution {
    /// Whether every number of the solution is finite.
    pub fn is_finite(&self) -> bool {
        let v = |x: &Vector3<f64>| x.iter().all(|c| c.is_finite());
        let pose = |p: &Isometry3<f64>| {
            v(&p.translation.vector) && p.rotation.coords.iter().all(|c| c.is_finite())
        };
        self.state.q.iter().all(|c| c.is_finite())
            && self.state.length.is_finite()
            && self.state.reaction.iter().all(|c| c.is_finite())
            && pose(&self.tip)
            && self.end.as_ref().is_none_or(pose)
            && v(&self.tip_wrench.force)
            && v(&self.tip_wrench.moment)
            && v(&self.base_wrench.force)
            && v(&self.base_wrench.moment)
            && self.shape.iter().all(|p| v(&p.coords))
            && self
                .tip_stiffness
                .is_none_or(|k| k.iter().all(|c| c.is_finite()))
            && self.report.residual.is_finite()
    }
}

/// K_s (spatial, about B's origin, B axes) → K at the tip point p in W axes:
/// ξ_s = A ξ_p, A = [[I, 0], [p̂, I]] (v_s = δp − δθ × p); F_s = B F_p, B = [[I, p̂], [0, I]]; K_p = B⁻¹ K_s A
/// plus the moving reference point's δm = −δp × f = f̂ δp; then rotated by
/// blockdiag(R_WB, R_WB).
fn stiffness_at_tip(
    k: &nalgebra::Matrix6<f64>,
    p: &Vector3<f64>,
    force: &Vector3<f64>,
    wb: &Isometry3<f64>,
) -> nalgebra::Matrix6<f64> {
    use crate::math::so3::hat;
    let mut a = nalgebra::Matrix6::identity();
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&hat(p));
    let mut b_inv = nalgebra::Matrix6::identity();
    b_inv.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hat(p)));
    let mut geometric = nalgebra::Matrix6::zeros();
    geometric
        .fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&hat(force));
    let r = wb.rotation.to_rotation_matrix().into_inner();
    let mut rot = nalgebra::Matrix6::zeros();
    rot.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    rot.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    rot * (b_inv * k * a + geometric) * rot.transpose()
}
