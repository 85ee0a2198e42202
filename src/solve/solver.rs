//! [`Solver`]: one rod solved again and again (an engine step by step), warm-started from its
//! last equilibrium, with the storage of the last solution and of one evaluation reused.

use nalgebra::Vector3;

use super::descent;
use super::driver::solve;
use super::error::SolveError;
use super::express::express_into;
use super::newton::{newton_in, Budget, Workspace};
use super::params::SolveParams;
use super::problem::Problem;
use super::report::{Solution, Stability, State};
use super::setup::system_of;
use super::system::{Kind, System};
use crate::rod::chain::Frame;

/// Reusable storage for the solves of one rod: the last solution (the next solve's warm
/// start) and the storage of a Newton run (evaluations, step, K's factorisation).
///
/// When the last equilibrium still satisfies the new problem to the tolerance (a settled
/// scene), [`Solver::solve`] confirms it with one evaluation into the kept buffers and
/// rewrites the kept solution in place, its tip stiffness too (from K's factorisation,
/// kept from the solve that found it): **no heap allocation** (pinned by
/// `tests/allocations.rs`). The stability verdict is then the last solve's: the state and,
/// to the tolerance, the loads are the same. Otherwise that evaluation starts Newton from
/// the last state, in the kept storage, as [`solve`] begins a warm solve, and the solution is
/// rewritten in place; where [`solve`] would do more (a stability assessment, energy
/// descent, a failure, a jump to another branch) it is [`solve`] warm-started from the last
/// state, and the new solution replaces the kept one. A failed solve keeps it
/// (`docs/solver.md` §7.2).
///
/// ```
/// use nalgebra::Vector3;
/// use rodchain::math::Wrench;
/// use rodchain::rod::{ElementModel, Material, Rod, Section};
/// use rodchain::solve::{LoadFrame, Problem, SolveParams, Solver, TipCondition};
///
/// let rod = Rod {
///     length: 1.0,
///     section: Section::circle(1e-3),
///     material: Material { youngs_modulus: 56e9, shear_modulus: 21.5e9, density: 0.0 },
/// };
/// let tip = TipCondition::Load {
///     wrench: Wrench::new(Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0)),
///     frame: LoadFrame::World,
/// };
/// let problem = Problem::new(rod, ElementModel::Thin, 40, tip);
/// let mut solver = Solver::new();
/// let cold = solver.solve(&problem, &SolveParams::default()).unwrap().report.iterations;
/// assert!(cold > 0);
/// // the same problem again: settled, confirmed by one evaluation
/// assert_eq!(solver.solve(&problem, &SolveParams::default()).unwrap().report.iterations, 0);
/// ```
#[derive(Default)]
pub struct Solver {
    solution: Option<Solution>,
    work: Box<Workspace>,
    /// The warm path's trial state (Newton runs on it, so that a failure keeps the warm start).
    trial: State,
    /// The shape and tip of the warm start in B, for the jump check.
    start_shape: Vec<Vector3<f64>>,
    start_tip: Frame,
}

impl std::fmt::Debug for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solver")
            .field("solution", &self.solution)
            .finish_non_exhaustive()
    }
}

impl Clone for Solver {
    /// The kept solution; the evaluation buffers are workspace and start empty.
    fn clone(&self) -> Self {
        Self {
            solution: self.solution.clone(),
            ..Self::default()
        }
    }
}

/// What the kept solution is to a new problem.
enum Kept {
    /// Still its equilibrium: rewritten in place.
    Settled,
    /// Of the same chain, evaluated at the new problem (in `work.ev`), not its equilibrium.
    Evaluated,
    /// Nothing kept, or of another chain.
    Unrelated,
}

impl Solver {
    /// A solver with nothing solved yet (the first solve is cold).
    pub fn new() -> Self {
        Self::default()
    }

    /// A solver whose next solve is warm-started from `solution` (solved elsewhere, e.g. at
    /// another step's n chosen from a tolerance).
    pub fn with_solution(solution: Solution) -> Self {
        Self {
            solution: Some(solution),
            ..Self::default()
        }
    }

    /// The last solution, if any.
    pub fn solution(&self) -> Option<&Solution> {
        self.solution.as_ref()
    }

    /// Forgets the last solution (the next solve is cold).
    pub fn reset(&mut self) {
        self.solution = None;
    }

    /// Solves `problem`, warm-started from the last solution (see the type's docs).
    pub fn solve(
        &mut self,
        problem: &Problem,
        params: &SolveParams,
    ) -> Result<&Solution, SolveError> {
        if problem.base != super::base::BaseCondition::Clamp {
            // the base's last frame is the best start (for a pin, its rotation: the pin's
            // is only a guess; a free base, its pose); a guide's start is its spring's rest
            let mut start = *problem;
            if let Some(last) = &self.solution {
                match problem.base {
                    super::base::BaseCondition::Pin => {
                        start.world_from_base.rotation = last.base.rotation
                    }
                    super::base::BaseCondition::Free => start.world_from_base = last.base,
                    _ => {}
                }
            }
            let warm = self.solution.as_ref().map(|s| &s.state);
            let found = solve(&start, params, warm)?;
            return Ok(self.solution.insert(found));
        }
        let system = system_of(problem, params)?;
        let kept = self.kept(problem, &system, params);
        if matches!(kept, Kept::Settled)
            || matches!(kept, Kept::Evaluated) && self.warm_newton(problem, &system, params)
        {
            return self.solution.as_ref().ok_or_else(|| SolveError::Invalid {
                field: "solver",
                message: "no solution kept".into(),
            });
        }
        let warm = self.solution.as_ref().map(|s| &s.state);
        let found = solve(problem, params, warm)?;
        Ok(self.solution.insert(found))
    }

    /// Whether the kept solution is still an equilibrium of `system` (then rewritten in
    /// place), or at least of the same chain (then evaluated into `work.ev`).
    fn kept(&mut self, problem: &Problem, system: &System, params: &SolveParams) -> Kept {
        let Some(solution) = &mut self.solution else {
            return Kept::Unrelated;
        };
        let chain = &solution.chain;
        if chain.model != system.model
            || chain.segments != system.segments
            || chain.rod != system.rod
            || solution.state.q.len() != chain.num_coordinates()
        {
            return Kept::Unrelated;
        }
        // a verdict kept from a solve that did not assess cannot stand for one that must
        if params.assess_stability && solution.report.stability == OFF {
            return Kept::Unrelated;
        }
        if let Kind::Guide {
            total_length: total,
            ..
        } = system.kind
        {
            if solution.state.length > total {
                return Kept::Unrelated;
            }
        }
        let ws = &mut *self.work;
        // the last solve's final evaluation is at this state: its joint rows stand unless
        // the loads changed (the ends moved relative to gravity), only the target is new
        system.eval_reusing(&solution.state, 1.0, &mut ws.ev);
        if !ws.ev.converged(params.tolerance) {
            return Kept::Evaluated;
        }
        let stiffness = if params.tip_stiffness {
            system.tip_stiffness_with(&solution.state, &ws.ev, &mut ws.work)
        } else {
            None
        };
        // a free tip has no stiffness to give
        if params.tip_stiffness && stiffness.is_none() && !matches!(system.kind, Kind::Load) {
            return Kept::Evaluated;
        }
        solution.state.boundary = Some(system.boundary());
        express_into(problem, system, &ws.ev, stiffness, solution);
        let report = &mut solution.report;
        report.iterations = 0;
        report.continuation_steps = 0;
        report.residual = ws.ev.norm;
        report.residual_history.clear();
        report.residual_history.push(ws.ev.norm);
        report.stable_branch_search = false;
        report.warm_start_lost = false;
        if !params.assess_stability {
            report.stability = OFF;
        }
        if solution.is_finite() {
            Kept::Settled
        } else {
            Kept::Unrelated
        }
    }

    /// The warm solve's first attempt, in the kept storage: Newton straight for the target
    /// from the kept state, whose evaluation `work.ev` already holds (the one that found it
    /// unsettled), as [`solve`] begins a warm solve. Returns false, with the kept solution
    /// unchanged, where [`solve`] would do more: a stability assessment asked for, energy
    /// descent (a free tip under conservative loads), or a Newton run that fails, jumps
    /// farther than [`SolveParams::max_continuation_jump`] from the warm start, or leaves a
    /// guide's length out of range. Then [`solve`] takes over.
    fn warm_newton(&mut self, problem: &Problem, system: &System, params: &SolveParams) -> bool {
        let Some(solution) = &mut self.solution else {
            return false;
        };
        if params.assess_stability || descent::applies(system) {
            return false;
        }
        let ws = &mut *self.work;
        self.start_shape.clear();
        self.start_shape.extend_from_slice(&ws.ev.kin.shape);
        self.start_tip = ws.ev.kin.tip;
        self.trial.clone_from(&solution.state);
        let limit = params.max_warm_iterations.min(params.max_total_iterations);
        let mut budget = Budget::new(limit);
        let x = &mut self.trial;
        let Ok(_) = newton_in(system, 1.0, x, params, &mut budget, ws, true) else {
            return false;
        };
        let kin = &ws.ev.kin;
        let jump = system.shape_distance(&self.start_shape, &self.start_tip, &kin.shape, &kin.tip);
        if jump > params.max_continuation_jump {
            return false;
        }
        if let Kind::Guide {
            total_length: total,
            ..
        } = system.kind
        {
            if x.length > total * (1.0 + 1e-12) || x.length <= 0.0 {
                return false;
            }
        }
        x.boundary = Some(system.boundary());
        let stiffness = if params.tip_stiffness {
            system.tip_stiffness_with(x, &ws.ev, &mut ws.work)
        } else {
            None
        };
        std::mem::swap(&mut solution.state, x);
        express_into(problem, system, &ws.ev, stiffness, solution);
        let report = &mut solution.report;
        report.iterations = budget.used;
        report.continuation_steps = 1;
        report.residual = ws.ev.norm;
        report.residual_history.clone_from(&ws.history);
        report.stability = OFF;
        report.stable_branch_search = false;
        report.warm_start_lost = false;
        if solution.is_finite() {
            true
        } else {
            // give the warm start back: the full solve reports the failure
            std::mem::swap(&mut solution.state, &mut self.trial);
            false
        }
    }
}

/// The verdict of a solve that did not assess stability.
const OFF: Stability = Stability::NotAssessed("stability assessment is switched off");
