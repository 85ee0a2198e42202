//! [`Solver`]: one rod solved again and again (an engine step by step), warm-started from its
//! last equilibrium, with the storage of the last solution and of one evaluation reused.

use super::driver::solve;
use super::error::SolveError;
use super::express::express_into;
use super::params::SolveParams;
use super::problem::Problem;
use super::report::Solution;
use super::setup::system_of;
use super::system::{Eval, Kind, System};

/// Reusable storage for the solves of one rod: the last solution (the next solve's warm
/// start) and the buffers of an evaluation.
///
/// When the last equilibrium still satisfies the new problem to the tolerance (a settled
/// scene), [`Solver::solve`] confirms it with one evaluation into the kept buffers and
/// rewrites the kept solution in place: **no heap allocation** (pinned by
/// `tests/allocations.rs`) unless the tip stiffness is asked for (its factorisation
/// allocates). The stability verdict is then the last solve's: the state and, to the
/// tolerance, the loads are the same. Otherwise it is [`solve`] warm-started from the last
/// state, and the new solution replaces the kept one; a failed solve keeps it.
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
    eval: Eval,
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
            eval: Eval::default(),
        }
    }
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
            eval: Eval::default(),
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
        let system = system_of(problem, params)?;
        if self.settled(problem, &system, params) {
            return self.solution.as_ref().ok_or_else(|| SolveError::Invalid {
                field: "solver",
                message: "no solution kept".into(),
            });
        }
        let warm = self.solution.as_ref().map(|s| &s.state);
        let found = solve(problem, params, warm)?;
        Ok(self.solution.insert(found))
    }

    /// Whether the kept solution is still an equilibrium of `system` (then rewritten in place).
    fn settled(&mut self, problem: &Problem, system: &System, params: &SolveParams) -> bool {
        let Some(solution) = &mut self.solution else {
            return false;
        };
        let chain = &solution.chain;
        if chain.model != system.model
            || chain.segments != system.segments
            || chain.rod != system.rod
            || solution.state.q.len() != chain.num_coordinates()
        {
            return false;
        }
        // a verdict kept from a solve that did not assess cannot stand for one that must
        let off = super::report::Stability::NotAssessed("stability assessment is switched off");
        if params.assess_stability && solution.report.stability == off {
            return false;
        }
        if let Kind::Guide(_, total) = system.kind {
            if solution.state.length > total {
                return false;
            }
        }
        system.eval_into(&solution.state, 1.0, &mut self.eval);
        if !self.eval.converged(params.tolerance) {
            return false;
        }
        let stiffness = if params.tip_stiffness {
            system.tip_stiffness_at(&solution.state, &self.eval)
        } else {
            None
        };
        if params.tip_stiffness && stiffness.is_none() {
            return false;
        }
        solution.state.boundary = Some(system.boundary());
        express_into(problem, system, &self.eval, stiffness, solution);
        let report = &mut solution.report;
        report.iterations = 0;
        report.continuation_steps = 0;
        report.residual = self.eval.norm;
        report.residual_history.clear();
        report.residual_history.push(self.eval.norm);
        report.stable_branch_search = false;
        report.warm_start_lost = false;
        if !params.assess_stability {
            report.stability = off;
        }
        solution.is_finite()
    }
}
