//! Pseudo-arclength continuation in the load (`docs/solver.md` §5.4): the path from the
//! straight rod for loads without a potential (a dead force with a couple on a spatial rod,
//! follower loads) where the proportional load path folds, so that continuation in λ
//! alone stops at the fold.
//!
//! | symbol | identifier |
//! |---|---|
//! | r(x, λ) = 0, the equilibrium at load λ | `System::eval` (the loads doubled: λ = 2μ) |
//! | a = −K⁻¹r, b = dx/dλ = −K⁻¹ ∂r/∂λ | `System::step`, `System::tangent` |
//! | ⟨(x, λ), (y, ν)⟩ = n·x·y + λν | `inner` |
//! | t = (t_x, t_λ), the unit tangent | `Tangent` |
//! | N = ⟨t, (x, λ) − (x_p, λ_p)⟩ = 0, the hyperplane through the prediction | `corrector` |
//!
//! The path (x(s), λ(s)) is parametrised by its arclength s in the inner product above (the
//! joint coordinates weighted by n, so that n‖δq‖² ≈ ∫|δκ|² ds·L does not grow with n).
//! Its tangent is t = ±(b, 1)/‖(b, 1)‖, the sign kept from one point to the next by
//! ⟨t, t_prev⟩ > 0: through a fold, where K is singular and b turns to infinity, t stays
//! smooth and its λ-component t_λ changes sign; that sign change is a turning point (a limit
//! point of the load), reported in `Report::turning_points` at the extremum of λ(s) with
//! dλ/ds = t_λ linear over the step (λ* = λ₀ + a s*/2, s* = a h/(a − b), a and b the two
//! points' t_λ, h the step).
//!
//! The walk starts where continuation in λ from the straight rod stopped (its last
//! equilibrium is a point of the same path; from the straight rod if it took no step).
//! Each step predicts by the Hermite curve through the last two tangents,
//! (x, λ) + s·t + s²/(2s₀)·(t − t₀) (s₀ the step before; Euler, (x, λ) + s·t, at the
//! first), and corrects on the hyperplane N = 0 through the prediction by Keller's
//! bordering [K77]: the Newton step of the bordered system [[K, r_λ], [t_xᵀ, t_λ]] is
//! dx = a + δλ·b with δλ = −(N + ⟨t_x, a⟩)/(⟨t_x, b⟩ + t_λ), two solves with K's factor,
//! regular through the fold where K alone is singular. The points on the way are corrected
//! to a scaled residual of 1e-6 (the last, at λ = 1, to `SolveParams::tolerance`). The step
//! s doubles after a corrector of at most two iterations (×1.5 after three, ×0.7 after five
//! or more) and halves after a failure or a jump farther than
//! `SolveParams::max_continuation_jump` from the prediction. When λ passes 1 the equilibrium
//! at λ = 1 is found by Newton from the secant between the last two points. A step that
//! passes a turning point on the far side of λ = 1 (λ rose through 1 and fell back within
//! it, or fell through and rose) is halved and taken again: the first equilibrium at the
//! load lies before that fold, and a secant across it would land on the one after it (the
//! 2-turn helix tilted 60° at α = 50, whose path turns at λ = 1.0006).
//!
//! [K77]: H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//! problems", in *Applications of Bifurcation Theory*, Academic Press, 1977, pp. 359–384.

use super::continuation::Stopped;
use super::newton::{newton, Budget, Converged, Failure};
use super::params::SolveParams;
use super::report::State;
use super::system::{advance, Kind, System};

/// The iterations continuation in λ alone may spend before this path takes over from its
/// last equilibrium (`cold::from_straight`): the shipped cases it solves take at most 19;
/// a fold stops it only after 100 to 160 (measured on the helices of
/// `tests/hard_cases/helices.rs`).
pub(crate) const HANDOVER: usize = 100;
/// The most steps one continuation may take.
const MAX_STEPS: usize = 2000;
/// The corrector iterations one step may take (at most `SolveParams::max_iterations`).
const CORRECTOR_ITERATIONS: usize = 6;
/// The scaled residual a point on the way must meet (the point at λ = 1 meets
/// `SolveParams::tolerance`): the path needs its points only near enough for the next
/// prediction and the tangent's sign.
const PATH_TOLERANCE: f64 = 1e-6;

/// Whether the path from the straight rod may be this continuation's: a tip load without
/// a potential (a conservative one is reached by energy descent, `solve::descent`).
pub(crate) fn applies(system: &System) -> bool {
    matches!(system.kind, Kind::Load) && !super::descent::applies(system)
}

/// A point of the path and its unit tangent.
#[derive(Clone)]
struct Point {
    x: State,
    lambda: f64,
    /// t_x and t_λ.
    tangent: (State, f64),
}

/// The way along the path: the doubled system (so that λ up to 2 is an evaluation at
/// μ = λ/2 < 1, where `System::tangent` is defined) and the weight of q.
struct Path {
    doubled: System,
    weight: f64,
}

/// c·x.
fn scaled(x: &State, c: f64) -> State {
    State {
        q: &x.q * c,
        reaction: x.reaction * c,
        length: x.length * c,
        boundary: x.boundary,
    }
}

impl Path {
    /// ⟨(dx, dλ), (dy, dν)⟩ = n·dx·dy + dλ·dν.
    fn inner(&self, a: &State, la: f64, b: &State, lb: f64) -> f64 {
        self.weight * a.q.dot(&b.q) + la * lb
    }

    /// b = dx/dλ at (x, λ).
    fn rate(&self, x: &State, lambda: f64) -> Option<State> {
        // dx/dμ at μ = λ/2, and dx/dλ = ½ dx/dμ
        let b = self.doubled.tangent(x, 0.5 * lambda)?;
        Some(scaled(&b, 0.5))
    }

    /// The unit tangent at (x, λ), oriented along `previous` (or towards growing λ).
    fn tangent(
        &self,
        x: &State,
        lambda: f64,
        previous: Option<&(State, f64)>,
    ) -> Option<(State, f64)> {
        let b = self.rate(x, lambda)?;
        let norm = self.inner(&b, 1.0, &b, 1.0).sqrt();
        let t = (scaled(&b, 1.0 / norm), 1.0 / norm);
        match previous {
            Some((px, pl)) if self.inner(&t.0, t.1, px, *pl) < 0.0 => {
                Some((scaled(&t.0, -1.0), -t.1))
            }
            _ => Some(t),
        }
    }

    /// Corrects the prediction (x_p, λ_p) on the hyperplane through it normal to `t`.
    /// Returns the equilibrium, its λ and the iterations taken.
    fn corrector(
        &self,
        predicted: (State, f64),
        t: &(State, f64),
        params: &SolveParams,
        budget: &mut Budget,
    ) -> Result<(State, f64, usize), Failure> {
        let (xp, lp) = predicted;
        let (mut x, mut lambda) = (xp.clone(), lp);
        let fail = |residual: f64, reason: &str, budget: bool| Failure {
            residual,
            reason: reason.into(),
            budget,
        };
        let mut last = f64::INFINITY;
        let most = CORRECTOR_ITERATIONS.min(params.max_iterations);
        for iteration in 0..=most {
            let ev = self.doubled.eval(&x, 0.5 * lambda);
            if !ev.norm.is_finite() {
                return Err(fail(
                    f64::MAX,
                    "the arclength corrector left the finite",
                    false,
                ));
            }
            if ev.converged(params.tolerance.max(PATH_TOLERANCE)) {
                return Ok((x, lambda, iteration));
            }
            // Newton from a good prediction contracts at once: a step that does not halve
            // the residual is a prediction too far (a shorter step is cheaper than more
            // iterations here)
            if iteration == most || (iteration >= 2 && ev.norm > 0.5 * last) {
                return Err(fail(
                    ev.norm,
                    "the arclength corrector did not converge",
                    false,
                ));
            }
            last = ev.norm;
            if budget.exhausted() {
                return Err(fail(ev.norm, &budget.ran_out(), true));
            }
            budget.used += 1;
            let a = self
                .doubled
                .step(&x, &ev, 0.5 * lambda)
                .map_err(|_| fail(ev.norm, "the Newton matrix is singular on the path", false))?;
            let b = self
                .rate(&x, lambda)
                .ok_or_else(|| fail(ev.norm, "the Newton matrix is singular on the path", false))?;
            // N = ⟨t, (x, λ) − (x_p, λ_p)⟩, δλ = −(N + ⟨t_x, a⟩)/(⟨t_x, b⟩ + t_λ)
            let offset = advance(&x, &xp, -1.0);
            let n = self.inner(&t.0, t.1, &offset, lambda - lp);
            let denominator = self.inner(&t.0, t.1, &b, 1.0);
            if denominator.abs() <= f64::EPSILON {
                return Err(fail(
                    ev.norm,
                    "the bordered matrix is singular on the path",
                    false,
                ));
            }
            let dl = -(n + self.inner(&t.0, 0.0, &a, 0.0)) / denominator;
            let dx = advance(&a, &b, dl);
            let alpha = self.doubled.step_cap(&x, &dx, params.max_joint_step);
            x = advance(&x, &dx, alpha);
            lambda += alpha * dl;
        }
        unreachable!("the loop returns at its last iteration")
    }
}

/// Where a walk along the path starts: the straight rod at λ = 0, or the last equilibrium
/// that continuation in λ reached before it stopped (a point of the same path).
pub(crate) type Start = Option<(State, f64)>;

/// What a walk does at each point it accepts: given the last two points, the turning
/// points passed and the budget, stop with a result (`Ok(Some)`), go on (`Ok(None)`) or
/// fail.
type Visit<'a, R> =
    dyn FnMut(&PathPoint, &PathPoint, &[f64], &mut Budget) -> Result<Option<R>, Failure> + 'a;

/// A point of the path as a visit sees it: the equilibrium x at λ and its unit tangent's
/// λ-component t_λ.
pub(crate) struct PathPoint {
    /// The equilibrium.
    pub(crate) x: State,
    /// Its load parameter.
    pub(crate) lambda: f64,
    /// dλ/ds there.
    pub(crate) rate: f64,
}

/// Walks the path from `start` (see the module documentation) until `visit` stops it.
/// Returns its result, the steps taken and the λ of every turning point passed, in order.
pub(crate) fn walk<R>(
    system: &System,
    start: Start,
    params: &SolveParams,
    budget: &mut Budget,
    visit: &mut Visit<'_, R>,
) -> Result<(R, usize, Vec<f64>), Stopped> {
    let stopped = |failure: Failure, reached: f64| Stopped {
        failure,
        reached,
        last: None,
    };
    let path = Path {
        doubled: System {
            loads: system.loads.scaled(2.0),
            ..system.clone()
        },
        weight: system.segments as f64,
    };
    let from_straight = start.is_none();
    let (x0, l0) = start.unwrap_or_else(|| (system.cold_start(), 0.0));
    let singular = || Failure {
        residual: f64::MAX,
        reason: "the Newton matrix is singular on the load path".into(),
        budget: false,
    };
    let t0 = path
        .tangent(&x0, l0, None)
        .ok_or_else(|| stopped(singular(), l0))?;
    // the first step: the linear response moved by half the allowed jump (from the
    // straight rod at most 0.25, a first step whose λ is under 1 %)
    let linear = system.configuration_distance(&advance(&x0, &t0.0, 1.0), &x0);
    let cap = if from_straight { 0.25 } else { 1.0 };
    let mut step = (0.5 * params.max_continuation_jump / linear.max(f64::MIN_POSITIVE)).min(cap);
    let mut here = Point {
        x: x0,
        lambda: l0,
        tangent: t0,
    };
    // the tangent at the point before `here` and the step between them: the predictor's
    // curvature
    let mut previous: Option<(State, f64, f64)> = None;
    let mut turning = Vec::new();
    let mut steps = 0;
    let min_step = params.min_continuation_step;
    while steps < MAX_STEPS {
        let predicted = predict(&here, previous.as_ref(), step);
        let corrected = path.corrector(predicted.clone(), &here.tangent, params, budget);
        let (x, lambda, iterations) = match corrected {
            Ok(found)
                if system.configuration_distance(&found.0, &predicted.0)
                    <= params.max_continuation_jump =>
            {
                found
            }
            Ok(_) => {
                step *= 0.5;
                if step < min_step {
                    return Err(stopped(
                        Failure {
                            residual: f64::MAX,
                            reason:
                                "the arclength continuation kept landing far from its predictions"
                                    .into(),
                            budget: false,
                        },
                        here.lambda,
                    ));
                }
                continue;
            }
            Err(failure) => {
                step *= 0.5;
                if failure.budget || step < min_step {
                    return Err(stopped(failure, here.lambda));
                }
                continue;
            }
        };
        if lambda < 0.0 {
            return Err(stopped(
                Failure {
                    residual: f64::MAX,
                    reason: "the load path turned back below the unloaded rod".into(),
                    budget: false,
                },
                here.lambda,
            ));
        }
        let Some(tangent) = path.tangent(&x, lambda, Some(&here.tangent)) else {
            return Err(stopped(singular(), lambda));
        };
        if tangent.1.signum() != here.tangent.1.signum() {
            // λ(s) between the two points with dλ/ds linear from a to b over the step h:
            // its extremum at s* = a h/(a − b), λ* = λ₀ + a s*/2
            let (a, b) = (here.tangent.1, tangent.1);
            let s_star = a * step / (a - b);
            let extremum = here.lambda + 0.5 * a * s_star;
            if (extremum - 1.0) * (here.lambda - 1.0) <= 0.0 && step > min_step {
                // the path crossed the load, then turned back, within the step: the first
                // equilibrium at the load lies before the fold, so the step is retaken
                // shorter until a point lands between the crossing and the fold
                step *= 0.5;
                continue;
            }
            turning.push(extremum);
        }
        steps += 1;
        let next = Point { x, lambda, tangent };
        let seen = visit(&here.seen(), &next.seen(), &turning, budget)
            .map_err(|failure| stopped(failure, here.lambda))?;
        if let Some(result) = seen {
            return Ok((result, steps, turning));
        }
        previous = Some((here.tangent.0.clone(), here.tangent.1, step));
        // the corrector's error falls as the square of the step: grow where it was easy
        step *= match iterations {
            0..=2 => 2.0,
            3 => 1.5,
            4 => 1.0,
            _ => 0.7,
        };
        here = next;
    }
    Err(stopped(
        Failure {
            residual: f64::MAX,
            reason: format!(
                "the arclength continuation took {MAX_STEPS} steps without reaching the load"
            ),
            budget: false,
        },
        here.lambda,
    ))
}

/// The prediction a step s from `here`: Euler along the tangent, x + s t (Hermite, with
/// the tangent t₀ of the point a step s₀ before, x + s t + s²/(2 s₀)(t − t₀), once
/// there is one).
fn predict(here: &Point, previous: Option<&(State, f64, f64)>, s: f64) -> (State, f64) {
    let (t, tl) = &here.tangent;
    let euler = (advance(&here.x, t, s), here.lambda + s * tl);
    match previous {
        Some((t0, tl0, s0)) => {
            let c = s * s / (2.0 * s0);
            let bend = advance(t, t0, -1.0);
            (advance(&euler.0, &bend, c), euler.1 + c * (tl - tl0))
        }
        _ => euler,
    }
}

impl Point {
    fn seen(&self) -> PathPoint {
        PathPoint {
            x: self.x.clone(),
            lambda: self.lambda,
            rate: self.tangent.1,
        }
    }
}

/// Pseudo-arclength continuation from `start` to λ = 1 (see the module documentation).
/// Returns the equilibrium at λ = 1, the steps taken and the λ of every turning point
/// passed, in order.
pub(crate) fn follow(
    system: &System,
    start: Start,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize, Vec<f64>), Stopped> {
    walk(
        system,
        start,
        params,
        budget,
        &mut |here, next, _, budget| {
            if next.lambda < 1.0 || here.lambda >= 1.0 {
                return Ok(None);
            }
            newton(system, 1.0, at_load(here, next), params, budget).map(Some)
        },
    )
}

/// The guess at λ = 1 on the secant between two points on either side of it.
pub(crate) fn at_load(a: &PathPoint, b: &PathPoint) -> State {
    let theta = (1.0 - a.lambda) / (b.lambda - a.lambda);
    advance(&a.x, &advance(&b.x, &a.x, -1.0), theta)
}
