//! Solver parameters.

/// Which linear algebra computes the Newton step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// The O(N) block semiseparable solve \[design §6\] (default).
    #[default]
    Structured,
    /// The dense O(N³) LU of the entry-by-entry Newton matrix (the paper's way; the oracle).
    Dense,
}

/// Parameters of the damped Newton method with continuation. `Default` gives the values
/// documented on each field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveParams {
    /// Convergence threshold on every row of the scaled residual (joint torques over joint
    /// stiffness \[rad or strain\], position errors over the rod length, rotation errors
    /// \[rad\], guide force over EI/l²), above that row's rounding floor: a row converges
    /// when |r_i| ≤ tolerance + ε_i, ε_i a bound on the rounding error of evaluating it
    /// (see `docs/solver.md`). Default 1e-10.
    pub tolerance: f64,
    /// Newton iterations allowed for one continuation step. Default 25.
    pub max_iterations: usize,
    /// Newton iterations allowed for a whole solve (every continuation step, the warm path,
    /// the fall-back from the straight rod and the stable-branch search together); past
    /// it the solve stops with [`SolveError::Diverged`](super::SolveError::Diverged) and
    /// says so. Default 400 (every hard case of the README takes under 120).
    pub max_total_iterations: usize,
    /// Of those, the iterations a warm start may spend (straight for the target, then along
    /// the boundaries between the warm state's problem and this one) before the solve falls
    /// back to continuation from the straight rod. Default 100.
    pub max_warm_iterations: usize,
    /// When the Newton step falls below the rounding of the state (no further iteration
    /// can change it) the iteration has reached the attainable accuracy: it is accepted as
    /// converged if the scaled residual is at most this, else reported as singular.
    /// Default 1e-7.
    pub stall_tolerance: f64,
    /// The largest change of any rotation coordinate in one Newton step \[rad\]; longer
    /// steps are scaled down. Default 0.5.
    pub max_joint_step: f64,
    /// The smallest continuation step before the solve gives up. Default 1e-4.
    pub min_continuation_step: f64,
    /// In continuation, an equilibrium farther than this from the predicted one (tip
    /// distance over L plus tip rotation \[rad\], see `Frame::distance`) is refused and the
    /// step shortened, so that the solve follows the branch that grows from the unloaded
    /// rod. Default 0.3.
    pub max_continuation_jump: f64,
    /// Whether to assess stability: the inertia of the energy Hessian (reduced to a held
    /// tip's constraints) from its block LDLᵀ factorisation, O(N) at every n, and its lowest
    /// eigenvalue by inverse iteration (`docs/solver.md` §3). Default true.
    pub assess_stability: bool,
    /// If the equilibrium found is unstable under conservative loads, look for a stable
    /// one from perturbed starts along the unstable directions. Default true.
    pub seek_stable_branch: bool,
    /// The largest axial strain that a pose or pin target may ask of an extensible rod
    /// before it is called unreachable. Default 0.01.
    pub max_axial_strain: f64,
    /// Whether to compute [`Solution::tip_stiffness`](super::Solution::tip_stiffness)
    /// (one more factorisation). Default false.
    pub tip_stiffness: bool,
    /// The linear solver. Default [`LinearSolver::Structured`].
    pub linear_solver: LinearSolver,
}

impl Default for SolveParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 25,
            max_total_iterations: 400,
            max_warm_iterations: 100,
            stall_tolerance: 1e-7,
            max_joint_step: 0.5,
            min_continuation_step: 1e-4,
            max_continuation_jump: 0.3,
            assess_stability: true,
            seek_stable_branch: true,
            max_axial_strain: 0.01,
            linear_solver: LinearSolver::Structured,
            tip_stiffness: false,
        }
    }
}
