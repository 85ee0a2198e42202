//! The outer iteration on the base's free motion u (module `base`): Newton on ∂E*/∂u = 0
//! with each evaluation a warm clamped solve, H = ∂²E*/∂u² by central differences of those
//! solves, and the equilibrium's stability from the clamped rod's and H's inertia
//! (`docs/solver.md` §8).

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

use super::base::{check, combined, conservative, reduction, BaseCondition};
use super::driver::solve;
use super::error::SolveError;
use super::params::SolveParams;
use super::problem::Problem;
use super::report::{Solution, Stability, State};

/// The outer iterations allowed before the base condition is reported as not met.
const MAX_OUTER: usize = 60;
/// The weight ramp's stages (a diverged outer iteration's retry).
const RAMP: usize = 4;
/// The central-difference step of H: rad for a turn, a fraction of L for a move. With the
/// base wrench accurate to ε_r (scaled, ~1e-10 from the inner tolerance) the column's error
/// is ε_r/h + O(h²)·|∂³E*| ≈ 1e-6 + 1e-8 (scaled by EI/L).
const STEP: f64 = 1e-4;
/// The longest outer step (rad, or fraction of L) before it is scaled down.
const MAX_STEP: f64 = 0.5;

/// One free motion of the base, in B's axes.
#[derive(Clone, Copy, Debug)]
enum Dof {
    /// A turn about B's axis i \[rad\].
    Turn(usize),
    /// A move along B's axis i \[fraction of L\].
    Move(usize),
    /// Travel along the guide's axis \[fraction of L\].
    Slide,
}

#[derive(Clone)]
struct Outer<'a> {
    problem: &'a Problem,
    /// The clamped problems' parameters while iterating: no stability assessment, no tip
    /// stiffness.
    quiet: SolveParams,
    dofs: Vec<Dof>,
    /// EI/L: the scale of a moment (and of f·L).
    scale: f64,
    length: f64,
    /// Inner Newton iterations spent.
    iterations: usize,
}

impl Outer<'_> {
    fn clamped(
        &mut self,
        base: &Isometry3<f64>,
        warm: Option<&State>,
        params: &SolveParams,
    ) -> Result<Solution, SolveError> {
        let mut p = *self.problem;
        p.base = BaseCondition::Clamp;
        p.world_from_base = *base;
        let s = match solve(&p, params, warm) {
            Ok(s) => s,
            Err(SolveError::Unstable { solution, .. }) => *solution,
            Err(e) => return Err(e),
        };
        self.iterations += s.report.iterations;
        Ok(s)
    }

    /// The base moved by u (B's axes): R exp(φ̂), p + R v.
    fn moved(&self, base: &Isometry3<f64>, u: &DVector<f64>) -> Isometry3<f64> {
        let (mut phi, mut v) = (Vector3::zeros(), Vector3::zeros());
        for (k, d) in self.dofs.iter().enumerate() {
            match *d {
                Dof::Turn(i) => phi[i] += u[k],
                Dof::Move(i) => v[i] += u[k] * self.length,
                Dof::Slide => v += self.axis() * (u[k] * self.length),
            }
        }
        base * Isometry3::new(v, phi)
    }

    fn axis(&self) -> Vector3<f64> {
        match self.problem.base {
            BaseCondition::Guide { axis, .. } => axis.normalize(),
            _ => Vector3::zeros(),
        }
    }

    /// ∂E*/∂u over EI/L: the support's moment (about the base point) and force on the rod
    /// in B's axes, a guide's aᵀf − P + k s.
    fn residual(&self, s: &Solution, base: &Isometry3<f64>) -> DVector<f64> {
        let to_b = base.rotation.inverse();
        let (m, f) = (to_b * s.base_wrench.moment, to_b * s.base_wrench.force);
        let l = self.length;
        DVector::from_iterator(
            self.dofs.len(),
            self.dofs.iter().map(|d| match *d {
                Dof::Turn(i) => m[i],
                Dof::Move(i) => f[i] * l,
                Dof::Slide => {
                    let BaseCondition::Guide {
                        force, stiffness, ..
                    } = self.problem.base
                    else {
                        unreachable!("a slide is a guide's")
                    };
                    let start = &self.problem.world_from_base;
                    let travel = self.axis().dot(
                        &(start.rotation.inverse()
                            * (base.translation.vector - start.translation.vector)),
                    );
                    (self.axis().dot(&f) - force + stiffness * travel) * l
                }
            }),
        ) / self.scale
    }

    /// H by central differences of warm clamped solves from `s`, and B = ∂W/∂u, the tip
    /// wrench's (\[m; f\], W axes, moment about the tip point) from the same solves.
    fn jacobian(
        &mut self,
        base: &Isometry3<f64>,
        s: &Solution,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), SolveError> {
        let d = self.dofs.len();
        let mut h = DMatrix::zeros(d, d);
        let mut tip = DMatrix::zeros(6, d);
        let quiet = self.quiet;
        let at = (self.residual(s, base), s.tip_wrench.as_vector());
        for k in 0..d {
            let mut ends = Vec::with_capacity(2);
            for sign in [1.0, -1.0] {
                let mut u = DVector::zeros(d);
                u[k] = sign * STEP;
                let b = self.moved(base, &u);
                ends.push(
                    self.clamped(&b, Some(&s.state), &quiet)
                        .map(|sk| (self.residual(&sk, &b), sk.tip_wrench.as_vector())),
                );
            }
            // central; one-sided where a side cannot be solved (past the rod's reach)
            let minus = ends.pop().expect("two sides");
            let plus = ends.pop().expect("two sides");
            let (p, m, width) = match (plus, minus) {
                (Ok(p), Ok(m)) => (p, m, 2.0 * STEP),
                (Ok(p), Err(_)) => (p, at.clone(), STEP),
                (Err(_), Ok(m)) => (at.clone(), m, STEP),
                (Err(e), Err(_)) => return Err(e),
            };
            h.set_column(k, &((p.0 - m.0) / width));
            tip.set_column(k, &((p.1 - m.1) / width));
        }
        Ok((h, tip))
    }

    /// Newton on ∂E*/∂u = 0 from `base`: the step −Σ vᵢ(vᵢᵀr)/max(|λᵢ|, floor) on the
    /// eigenvectors of H's symmetric part (downhill in E* also where H is indefinite or
    /// singular, as at a pendulum held level; no motion along a neutral direction with no
    /// residual), at most [`MAX_STEP`] long, halved until |r| decreases, or E* does (its
    /// change ½(r₀ + r₁)ᵀδ) with |r| at most doubled.
    fn iterate(
        &mut self,
        mut base: Isometry3<f64>,
        warm: Option<&State>,
        tol: f64,
    ) -> Result<(Isometry3<f64>, Solution), SolveError> {
        let quiet = self.quiet;
        let mut s = self.clamped(&base, warm, &quiet)?;
        let mut r = self.residual(&s, &base);
        let energy = conservative(self.problem);
        for _ in 0..MAX_OUTER {
            if r.amax() <= tol {
                return Ok((base, s));
            }
            let (h, _) = self.jacobian(&base, &s)?;
            let mut step = if energy {
                let eig = ((&h + h.transpose()) * 0.5).symmetric_eigen();
                let lmax = eig.eigenvalues.amax();
                // only a guard against dividing by a zero (a level pendulum's swing); the
                // step's length is capped below
                let floor = (1e-9 * lmax).max(1e-12);
                let mut step = DVector::zeros(r.len());
                for (i, lambda) in eig.eigenvalues.iter().enumerate() {
                    let v = eig.eigenvectors.column(i);
                    step -= v * (v.dot(&r) / lambda.abs().max(floor));
                }
                step
            } else {
                h.clone()
                    .svd(true, true)
                    .solve(&(-&r), 1e-10 * h.amax().max(1e-300))
                    .map_err(|e| self.failed(r.amax(), format!("the base's Newton step: {e}")))?
            };
            let longest = step.amax();
            if longest > MAX_STEP {
                step *= MAX_STEP / longest;
            }
            let mut accepted = None;
            for _ in 0..8 {
                let b = self.moved(&base, &step);
                if let Ok(sb) = self.clamped(&b, Some(&s.state), &quiet) {
                    let rb = self.residual(&sb, &b);
                    // downhill in E* (trapezoidal: exact to third order) and |r| at most
                    // doubled, so that a stiff direction's overshoot is not taken for descent
                    let descends =
                        energy && (&r + &rb).dot(&step) < 0.0 && rb.norm() <= 2.0 * r.norm();
                    if rb.norm() < r.norm() || descends {
                        accepted = Some((b, sb, rb));
                        break;
                    }
                }
                step *= 0.5;
            }
            let Some((b, sb, rb)) = accepted else {
                return Err(self.failed(
                    r.amax(),
                    format!(
                        "the {} base found no step that lowers its residual: the base condition has no equilibrium near this start (a load along a free direction of the base that nothing balances?)",
                        self.problem.base.name()
                    ),
                ));
            };
            (base, s, r) = (b, sb, rb);
        }
        Err(self.failed(
            r.amax(),
            format!(
                "the {} base's condition was not met in {MAX_OUTER} outer iterations",
                self.problem.base.name()
            ),
        ))
    }

    fn failed(&self, residual: f64, reason: String) -> SolveError {
        SolveError::diverged(self.iterations, residual, 1.0, reason)
    }
}

/// Solves a problem whose base is not clamped (see module `base`).
pub(crate) fn solve_base(
    problem: &Problem,
    params: &SolveParams,
    warm: Option<&State>,
) -> Result<Solution, SolveError> {
    check(problem)?;
    let planar = problem.model.is_planar();
    let dofs: Vec<Dof> = match problem.base {
        BaseCondition::Clamp => unreachable!("a clamped base is solved directly"),
        BaseCondition::Pin if planar => vec![Dof::Turn(1)],
        BaseCondition::Pin => (0..3).map(Dof::Turn).collect(),
        BaseCondition::Free if planar => vec![Dof::Turn(1), Dof::Move(0), Dof::Move(2)],
        BaseCondition::Free => (0..3).map(Dof::Turn).chain((0..3).map(Dof::Move)).collect(),
        BaseCondition::Guide { .. } => vec![Dof::Slide],
    };
    let rod = &problem.rod;
    let scale = rod.bending_stiffness_x().max(rod.bending_stiffness_y()) / rod.length;
    // the clamped solves are not assessed (so no stable-branch search follows them), but
    // `seek_stable_branch` is kept: a cold clamped solve whose exact iteration fails from
    // the spring's state restarts along its most unstable direction (`cold::penalised`),
    // which a heavy cable's first solve at its start base needed (a pinned base with a
    // clamped tip, wL³/EI = 3.9e3, n = 20: 400 iterations and `diverged` without it)
    let quiet = SolveParams {
        assess_stability: false,
        tip_stiffness: false,
        ..*params
    };
    let mut outer = Outer {
        problem,
        quiet,
        dofs,
        scale,
        length: rod.length,
        iterations: 0,
    };
    let tol = 100.0 * params.tolerance;
    let (base, s) = match outer.iterate(problem.world_from_base, warm, tol) {
        Err(error @ SolveError::Diverged { .. }) if problem.gravity.norm() > 0.0 => {
            weight_ramp(&mut outer, warm, tol).ok_or(error)?
        }
        found => found?,
    };
    let (mut base, mut solution, turn) = finish(&mut outer, params, base, s)?;
    // an unstable base: restart turned by π about its most unstable turn, once (a pendulum
    // standing up hangs down; an arch between two pins sags)
    if let (true, Some(turn)) = (params.seek_stable_branch, turn) {
        let start = base * Isometry3::new(Vector3::zeros(), turn * std::f64::consts::PI);
        if let Ok((b, s)) = outer.iterate(start, None, tol) {
            if let Ok((b, s, _)) = finish(&mut outer, params, b, s) {
                if s.report.stability.is_stable_or_neutral() {
                    (base, solution) = (b, s);
                    solution.report.stable_branch_search = true;
                }
            }
        }
    }
    solution.base = base;
    solution.report.iterations = outer.iterations;
    match solution.report.stability {
        Stability::Unstable { min_eigenvalue, .. } if min_eigenvalue.is_finite() => {
            Err(SolveError::Unstable {
                min_eigenvalue,
                solution: Box::new(solution),
            })
        }
        _ => Ok(solution),
    }
}

/// The weight in [`RAMP`] equal stages, each outer iteration from the last stage's base and
/// state: a nearly cable-like rod (wL³/EI ≈ 10⁴ between pins) that finds no way from the
/// straight rod at its full weight finds one from a fraction of it. `None` if a stage fails.
fn weight_ramp(
    outer: &mut Outer,
    warm: Option<&State>,
    tol: f64,
) -> Option<(Isometry3<f64>, Solution)> {
    let problem = *outer.problem;
    let (mut base, mut state) = (problem.world_from_base, warm.cloned());
    for k in 1..=RAMP {
        let staged = Problem {
            gravity: problem.gravity * (k as f64 / RAMP as f64),
            world_from_base: base,
            ..problem
        };
        let mut stage = Outer {
            problem: &staged,
            iterations: 0,
            ..outer.clone()
        };
        let found = stage.iterate(base, state.as_ref(), tol);
        outer.iterations += stage.iterations;
        let (b, s) = found.ok()?;
        if k == RAMP {
            return Some((b, s));
        }
        (base, state) = (b, Some(s.state));
    }
    None
}

/// The base found, its solution and the most unstable turn (unit axis, B), if unstable.
type Finished = (Isometry3<f64>, Solution, Option<Vector3<f64>>);

/// The converged base's final clamped solve (stability, tip stiffness as asked) and the
/// whole system's verdict, and the most unstable turn (unit axis, B) for the restart.
fn finish(
    outer: &mut Outer,
    params: &SolveParams,
    base: Isometry3<f64>,
    s: Solution,
) -> Result<Finished, SolveError> {
    let last = SolveParams {
        seek_stable_branch: false,
        ..*params
    };
    let mut solution = outer.clamped(&base, Some(&s.state), &last)?;
    let mut unstable = None;
    let energy = conservative(outer.problem);
    if energy && (params.assess_stability || solution.tip_stiffness.is_some()) {
        let (h, b) = outer.jacobian(&base, &solution)?;
        let eig = ((&h + h.transpose()) * 0.5).symmetric_eigen();
        if let Some(k) = &mut solution.tip_stiffness {
            *k -= reduction(&eig, &b, outer.scale);
        }
        if params.assess_stability {
            let values: Vec<f64> = eig.eigenvalues.iter().copied().collect();
            solution.report.stability = combined(&solution.report.stability, &values, outer.scale);
            let (i, _) = eig.eigenvalues.argmin();
            if matches!(solution.report.stability, Stability::Unstable { .. }) {
                let v = eig.eigenvectors.column(i);
                let mut turn = Vector3::zeros();
                for (k, d) in outer.dofs.iter().enumerate() {
                    if let Dof::Turn(j) = *d {
                        turn[j] = v[k];
                    }
                }
                if turn.norm() > 1e-3 {
                    unstable = Some(turn.normalize());
                }
            }
        }
    } else if !energy {
        solution.report.stability = Stability::NotAssessed(
            "a follower load has no energy: the base's stability is not assessed",
        );
        solution.tip_stiffness = None;
    }
    Ok((base, solution, unstable))
}
