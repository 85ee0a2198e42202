//! The Newton step of each problem: δθ eliminated by O(N) solves, then a small bordered
//! system for the reaction and length; its storage ([`Work`]) kept between steps.

use nalgebra::{DVector, Matrix6, SMatrix, SVector, Vector3, Vector6};

use super::super::params::LinearSolver;
use super::super::report::State;
use super::super::structured::SingularMatrix;
use super::kfactor::KFactor;
use super::{active_components, Eval, Kind, System};
use crate::math::se3::{split, stack};
use crate::rod::BlockKind;

/// The storage a Newton step and a tip stiffness reuse: K factored, and the vectors of its
/// solves (no allocation once they have this system's size).
#[derive(Clone, Debug, Default)]
pub(crate) struct Work {
    pub(crate) k: KFactor,
    rhs: DVector<f64>,
    y_tau: DVector<f64>,
    y_l: DVector<f64>,
    y_f: DVector<f64>,
}

/// The small bordered system's order: at most six constraint rows and the guide's length.
pub(crate) const BORDER: usize = 7;

/// A (at most) 7×7 system solved with rows and columns past `size` set to the identity.
pub(crate) fn solve_small(
    m: &SMatrix<f64, BORDER, BORDER>,
    b: &SVector<f64, BORDER>,
) -> Option<SVector<f64, BORDER>> {
    m.lu().solve(b).filter(|x| x.iter().all(|v| v.is_finite()))
}

/// What a held tip's small system is made of, from one factorisation of K: the constraint
/// rows A = L J as a map L of the tip twist (its first a rows), A K⁻¹ Aᵀ = L S Lᵀ, and for a
/// guide A K⁻¹ ∂τ/∂l.
pub(crate) struct Border {
    pub(crate) rows: &'static [usize],
    pub(crate) offset: usize,
    pub(crate) map: Matrix6<f64>,
    pub(crate) compliance: Matrix6<f64>,
    /// J K⁻¹ ∂τ/∂l (a guide's length column; zero otherwise), through L.
    pub(crate) length: Vector6<f64>,
    /// W, the diagonal of the spring on the constraint rows that regularises K (its first
    /// a entries; zero when K is factored alone): K_W = K + AᵀWA is factored, and
    /// `compliance` is A K_W⁻¹ Aᵀ, whose inverse is (A K⁻¹ Aᵀ)⁻¹ + W (Woodbury).
    pub(crate) weights: Vector6<f64>,
}

impl Border {
    /// The bordered step's small matrix, padded with the identity to 7 × 7: L S Lᵀ on the a
    /// constraint rows and, for a guide, the length's column j_l − A y_l and the force
    /// condition's row (0, z_g)ᵀ with a zero corner: \[L S Lᵀ, j_l − A y_l; (0, z_g)ᵀ, 0\].
    pub(crate) fn small_matrix(
        &self,
        system: &System,
        x: &State,
        ev: &Eval,
    ) -> SMatrix<f64, BORDER, BORDER> {
        let a = self.rows.len();
        let mut m = SMatrix::<f64, BORDER, BORDER>::identity();
        for i in 0..a {
            for j in 0..a {
                m[(i, j)] = self.compliance[(i, j)];
            }
        }
        if let Kind::Guide { target: t, .. } = system.kind {
            let jl = stack(&Vector3::zeros(), &(ev.kin.tip.position / x.length));
            let z = t.rotation.column(2);
            for (i, &r) in self.rows.iter().enumerate() {
                m[(i, a)] = jl[r] - self.length[i];
                m[(a, i)] = if r >= 3 { z[r - 3] } else { 0.0 };
            }
            m[(a, a)] = 0.0;
        }
        m
    }
}

/// The tension, in units of EI/L², above which a clamped or pinned tip's K is factored with
/// the spring of [`System::regularising_weights`]: a rod stretched to T·L²/EI = kL² has
/// bending modes at its held tip that the held end's constraint stiffens but K alone does
/// not, whose stiffness in K falls like e^(−kL) (T·L²/EI ≈ 2·10³ on the carriages' S-bend:
/// two singular values of K below ε‖K‖).
const REGULARISE_TENSION: f64 = 100.0;

impl System {
    /// The diagonal W of the spring that regularises a clamp's or a pin's K at λ = 1 when
    /// the tip force exceeds [`REGULARISE_TENSION`]·EI/L² (zero otherwise): the continuation
    /// spring at λ = ½, W = C₀⁻¹ (EI/L per rotation row, 3EI/L³ per position row), as stiff
    /// as the unloaded rod. The bordered system [[K, −Aᵀ], [A, 0]] is unchanged by adding
    /// AᵀW times its constraint rows to its joint rows, which makes its joint block
    /// K_W = K + AᵀWA; K_W is regular wherever K is on the constraint's null space, as at a
    /// stable clamped equilibrium, however singular K alone is.
    pub(super) fn regularising_weights(&self, x: &State, regularise: bool) -> Vector6<f64> {
        let mut w = Vector6::zeros();
        // the O(N) sweep of `LinearSolver::Structured` loses ~e^(2kL)·ε on such a rod
        // whatever the spring (its error, not K's singularity, limits it): only the dense
        // LU is regularised
        let held =
            matches!(self.kind, Kind::Pose(_) | Kind::Pin(_)) && self.solver == LinearSolver::Dense;
        let l = self.rod.length;
        let force = x.reaction.fixed_rows::<3>(3).norm();
        if !(regularise && held && force * l * l > REGULARISE_TENSION * self.reference_bending()) {
            return w;
        }
        let (rows, offset) = self.border_rows();
        let c0 = self.spring(0.5);
        for (i, &r) in rows.iter().enumerate() {
            w[i] = 1.0 / c0[offset + r];
        }
        w
    }

    /// Factors K at `ev` into `work` (reused where `reuse` and it was made at the same q,
    /// l and loads), regularised by the spring of [`System::regularising_weights`] when
    /// `regularise` (the exact problem, λ = 1), and forms the small system's parts for a
    /// held tip.
    pub(crate) fn border(
        &self,
        x: &State,
        ev: &Eval,
        work: &mut Work,
        reuse: bool,
        regularise: bool,
    ) -> Result<Border, SingularMatrix> {
        let (rows, offset) = self.border_rows();
        let map = self.constraint_map(&ev.kin.tip.position);
        let weights = self.regularising_weights(x, regularise);
        // M = Lᵀ W L on tip twists (A = L J)
        let spring = (weights != Vector6::zeros())
            .then(|| map.transpose() * Matrix6::from_diagonal(&weights) * map);
        work.k.factor(self.solver, x, ev, spring, reuse)?;
        let s = work.k.compliance(ev)?;
        let mut length = Vector6::zeros();
        if matches!(self.kind, Kind::Guide { .. }) {
            self.length_derivative_into(x, ev, &mut work.rhs);
            length = map * work.k.solve(ev, &work.rhs, &mut work.y_l)?;
        }
        Ok(Border {
            rows,
            offset,
            map,
            compliance: map * s * map.transpose(),
            length,
            weights,
        })
    }

    /// The Newton step δx at `ev` (the full step; the caller damps it).
    pub(crate) fn step(&self, x: &State, ev: &Eval, lambda: f64) -> Result<State, SingularMatrix> {
        let mut dx = State::default();
        self.step_into(x, ev, lambda, &mut Work::default(), &mut dx)?;
        Ok(dx)
    }

    /// [`System::step`] into `dx` with the storage of `work` (no allocation once both have
    /// this system's size); at λ = 1 a factorisation of K that `work` holds from the same
    /// evaluation is reused.
    ///
    /// Load: δθ = −K⁻¹τ. Held tips, with A = L J the constraint rows (L selects the active
    /// components of the tip twist; L = Λ(p) for a pin) and C the continuation spring: the
    /// bordered system K δθ − Aᵀ δλ = −τ, A δθ + C δλ = −e gives, with the Schur complement
    /// A K⁻¹ Aᵀ = L S Lᵀ (S = J K⁻¹ Jᵀ the tip compliance, one O(N) sweep),
    /// δλ = (L S Lᵀ + C)⁻¹ (A K⁻¹τ − e) and δθ = K⁻¹(Aᵀδλ − τ). Guide: with y_l = K⁻¹ ∂τ/∂l,
    /// \[L S Lᵀ + C, j_l − A y_l; (0, z_g)ᵀ, 0\] \[δF; δl\] = \[A K⁻¹τ − e; −z_gᵀ f\] and
    /// δθ = K⁻¹(Jᵀ δF − τ) − y_l δl. A clamp or pin in tension (kL ≥ 20, where the sweep
    /// loses digits) takes the same step in body coordinates instead (`system::body`).
    pub(crate) fn step_into(
        &self,
        x: &State,
        ev: &Eval,
        lambda: f64,
        work: &mut Work,
        dx: &mut State,
    ) -> Result<(), SingularMatrix> {
        let n = x.q.len();
        if dx.q.len() != n {
            dx.q = DVector::zeros(n);
        }
        dx.reaction = Vector6::zeros();
        dx.length = 0.0;
        dx.boundary = None;
        // a tensioned clamp or pin: the sweep loses ~e^(2kL)·ε, the body-coordinate step not
        if self.body_step_applies(x, ev) {
            if self.body_step_into(x, ev, lambda, dx) {
                return Ok(());
            }
            dx.reaction = Vector6::zeros();
        }
        self.sweep_step_into(x, ev, lambda, work, dx)
    }

    /// [`System::step_into`] by the joint-coordinate sweep alone (`dx` sized and cleared).
    pub(crate) fn sweep_step_into(
        &self,
        x: &State,
        ev: &Eval,
        lambda: f64,
        work: &mut Work,
        dx: &mut State,
    ) -> Result<(), SingularMatrix> {
        let reuse = lambda >= 1.0;
        if let Kind::Load = self.kind {
            work.k.factor(self.solver, x, ev, None, reuse)?;
            work.k.solve(ev, &ev.tau, &mut dx.q)?;
            dx.q.neg_mut();
            return Ok(());
        }
        let border = self.border(x, ev, work, reuse, lambda >= 1.0)?;
        let (rows, offset, a) = (border.rows, border.offset, border.rows.len());
        let ay_tau = border.map * work.k.solve(ev, &ev.tau, &mut work.y_tau)?;
        let spring = self.spring(lambda);
        // the small system [L S Lᵀ + C, …] z = b, padded with the identity to 7 × 7
        let mut m = border.small_matrix(self, x, ev);
        let mut b = SVector::<f64, BORDER>::zeros();
        for i in 0..a {
            m[(i, i)] += spring[offset + rows[i]];
            b[i] = ay_tau[i] - ev.constraint[rows[i]];
        }
        if let Kind::Guide { .. } = self.kind {
            b[a] = -ev.constraint[6];
        }
        let z = solve_small(&m, &b).ok_or(SingularMatrix::Constraint)?;
        // δθ = K⁻¹(Aᵀδλ) − y_τ (− y_l δl), Aᵀδλ = Jᵀ w with w = Lᵀ δλ: K⁻¹Jᵀw from the
        // compliance sweep's kept α, no further sweep
        let w = border.map.transpose() * Vector6::from_fn(|i, _| if i < a { z[i] } else { 0.0 });
        work.k
            .solve_jacobian_transpose(ev, &w, &mut work.rhs, &mut work.y_f)?;
        dx.q.copy_from(&work.y_f);
        dx.q -= &work.y_tau;
        // with K_W = K + AᵀWA factored, δθ is the same formula and δλ gains W e
        for (j, &r) in rows.iter().enumerate() {
            dx.reaction[offset + r] = z[j] + border.weights[j] * ev.constraint[r];
        }
        if matches!(self.kind, Kind::Guide { .. }) {
            dx.q.axpy(-z[a], &work.y_l, 1.0);
            dx.length = z[a];
        }
        Ok(())
    }

    /// The reaction components the constraint rows carry and where they sit in a spatial
    /// wrench: (active components, 0) for a pose or guide (the wrench itself), (x, (y,) z
    /// of the force, 3) for a pin.
    pub(crate) fn border_rows(&self) -> (&'static [usize], usize) {
        match (self.kind, self.model.is_planar()) {
            (Kind::Pin(_), true) => (&[0, 2], 3),
            (Kind::Pin(_), false) => (&[0, 1, 2], 3),
            _ => (active_components(self.model), 0),
        }
    }

    /// ∂τ/∂l into `out`: the chain at length l is the l-scaled copy of the unit chain, so ω′ is fixed,
    /// v′ ∝ l, the weights' moments ∝ l² and their forces ∝ l \[CZ18 appendix B, eq. 33\]:
    /// ∂τ_k/∂l = ∂k_k/∂l θ_k − v′_k·f_k/l − ξ′_kᵀ\[2 M_w/l; f_w/l\].
    pub(crate) fn length_derivative_into(&self, x: &State, ev: &Eval, out: &mut DVector<f64>) {
        let l = x.length;
        if out.len() != x.q.len() {
            *out = DVector::zeros(x.q.len());
        }
        out.copy_from(&ev.stiffness_dl);
        out.component_mul_assign(&x.q);
        for block in &ev.kin.blocks {
            let (_, f) = split(&ev.load_state.joint_wrench(block.element));
            let (mw, fw) = split(&ev.load_state.distal_weight[block.element]);
            let dw = stack(&(mw * (2.0 / l)), &(fw / l));
            for i in 0..block.dim() {
                let c = ev.kin.columns[block.start + i];
                let (_, v) = split(&c);
                out[block.start + i] -= v.dot(&f) / l + c.dot(&dw);
            }
        }
    }

    /// The step scaled so that no rotation coordinate moves more than `max_rot` and no
    /// strain more than 1e-2, and the length by at most 20 %.
    pub(crate) fn step_cap(&self, x: &State, dx: &State, max_rot: f64) -> f64 {
        let mut scale: f64 = 1.0;
        // every element has the model's blocks in the same order (no list of blocks built)
        let mut start = 0;
        for _ in 0..self.segments {
            for kind in self.model.blocks() {
                let limit = match kind {
                    BlockKind::Prismatic(_) => 1e-2,
                    _ => max_rot,
                };
                for d in dx.q.rows(start, kind.dim()).iter() {
                    if d.abs() > limit {
                        scale = scale.min(limit / d.abs());
                    }
                }
                start += kind.dim();
            }
        }
        if dx.length.abs() > 0.2 * x.length {
            scale = scale.min(0.2 * x.length / dx.length.abs());
        }
        scale
    }
}

/// x + α δx.
pub(crate) fn advance_into(x: &State, dx: &State, alpha: f64, out: &mut State) {
    if out.q.len() != x.q.len() {
        out.q = x.q.clone();
    }
    out.q.copy_from(&x.q);
    out.q.axpy(alpha, &dx.q, 1.0);
    out.reaction = x.reaction + dx.reaction * alpha;
    out.length = x.length + dx.length * alpha;
    out.boundary = x.boundary;
}

/// x + α δx.
pub(crate) fn advance(x: &State, dx: &State, alpha: f64) -> State {
    State {
        q: &x.q + &dx.q * alpha,
        reaction: x.reaction + dx.reaction * alpha,
        length: x.length + dx.length * alpha,
        boundary: x.boundary,
    }
}
