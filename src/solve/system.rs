//! The four equilibrium problems as residuals r(x) and Newton steps, in the base frame B
//! \[CZ18 eqs. 19–27; design §5–6\].
//!
//! | problem | unknowns x | residual r(x) |
//! |---|---|---|
//! | load | θ | τ = K_θ θ − Jᵀ F(θ) |
//! | pose | θ, F | τ, e = log(g g_t⁻¹)∨ |
//! | pin | θ, f | τ (F = \[p × f; f\]), p − p_t |
//! | guide | θ, F, l | τ, e, z_gᵀ f |
//!
//! The spatial pose error e has Jacobian J + O(|e|), so Newton stays quadratic (design §5).
//! Each step eliminates δθ with Y = K⁻¹\[Jᵀ … τ\] (one O(N) solve with a few right-hand sides)
//! and solves a 3×3, 6×6 or 7×7 system for the reaction and length.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x6, Vector3, Vector6};

use super::dense::{dense_solve, dense_tangent};
use super::loads::{point_velocity_map, LoadState, Loads};
use super::params::LinearSolver;
use super::report::State;
use super::structured::SingularMatrix;
use super::tangent::{joint_residual, Tangent};
use crate::math::se3::{self, split, stack};
use crate::rod::chain::{Frame, Kinematics};
use crate::rod::{BlockKind, Chain, ElementModel, Rod};

/// A target pose in B, as rotation and position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Target {
    pub(crate) rotation: Matrix3<f64>,
    pub(crate) position: Vector3<f64>,
}

/// What holds the tip, in B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Loads only (the tip loads live in `System::loads`).
    Load,
    /// Clamped at a pose.
    Pose(Target),
    /// Point held.
    Pin(Vector3<f64>),
    /// Sliding guide with total length L₀.
    Guide(Target, f64),
}

/// One problem in B, ready for Newton's method.
#[derive(Clone, Debug)]
pub(crate) struct System {
    pub(crate) rod: Rod,
    pub(crate) model: ElementModel,
    pub(crate) segments: usize,
    /// Tip loads (load problems) and gravity, in B, at full strength.
    pub(crate) loads: Loads,
    pub(crate) kind: Kind,
    pub(crate) solver: LinearSolver,
}

/// The components of a spatial twist or wrench \[ω; v\] that a chain can move: all six, or
/// (ω_y, v_x, v_z) for a planar chain.
pub(crate) fn active_components(model: ElementModel) -> &'static [usize] {
    if model.is_planar() {
        &[1, 3, 5]
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

/// The system evaluated at one x.
pub(crate) struct Eval {
    pub(crate) chain: Chain,
    pub(crate) kin: Kinematics,
    pub(crate) stiffness: DVector<f64>,
    pub(crate) stiffness_dl: DVector<f64>,
    pub(crate) loads: Loads,
    pub(crate) load_state: LoadState,
    pub(crate) tau: DVector<f64>,
    /// Constraint residuals (pose error, position error, guide force), unscaled.
    pub(crate) constraint: DVector<f64>,
    /// The scaled residual (see `SolveParams::tolerance`).
    pub(crate) scaled: DVector<f64>,
    /// ‖scaled‖∞.
    pub(crate) norm: f64,
    /// Per row of `scaled`: the rounding error its evaluation can carry (see
    /// [`rounding_floor`]); Newton cannot drive a row below it.
    pub(crate) floor: DVector<f64>,
}

/// The safety factor on the rounding-error bounds of the residual rows: the rows are sums of
/// O(n) products, whose errors grow like √n·ε in practice and n·ε at worst.
fn floor_factor(elements: usize) -> f64 {
    16.0 * (1.0 + (elements as f64).sqrt())
}

/// A bound on the rounding error of a joint row τ_i/k_i = θ_i − ξ′_iᵀF_i/k_i, computed from
/// the magnitudes that enter it: ε·(|k_i θ_i| + Σ_j |ξ′_ij||F_ij|)/k_i times
/// [`floor_factor`]. A stiff axial element (k = EA/δ ~ 1e8 N) under a large moment about B's
/// origin has a floor far above 1e-16, and a fixed threshold below it would never be met.
fn rounding_floor(
    stiffness: &DVector<f64>,
    q: &DVector<f64>,
    kin: &Kinematics,
    load_state: &LoadState,
    elements: usize,
) -> DVector<f64> {
    let c = floor_factor(elements) * f64::EPSILON;
    let mut floor = DVector::zeros(q.len());
    for block in &kin.blocks {
        let f = load_state.joint_wrench(block.element).abs();
        for i in 0..block.dim() {
            let j = block.start + i;
            let k = stiffness[j];
            let magnitude = (k * q[j]).abs() + kin.columns[j].abs().dot(&f);
            floor[j] = c * magnitude / k;
        }
    }
    floor
}

impl Eval {
    /// ½‖scaled‖², the line-search merit.
    pub(crate) fn merit(&self) -> f64 {
        0.5 * self.scaled.norm_squared()
    }

    /// Whether every row is within `tolerance` of zero, above its rounding floor:
    /// |r_i| ≤ tolerance + floor_i.
    pub(crate) fn converged(&self, tolerance: f64) -> bool {
        self.norm.is_finite()
            && self
                .scaled
                .iter()
                .zip(self.floor.iter())
                .all(|(r, f)| r.abs() <= tolerance + f)
    }
}

/// The spatial pose error log(g g_t⁻¹)∨ in B.
fn pose_error(tip: &Frame, target: &Target) -> Vector6<f64> {
    let g = tip.isometry();
    let t = Frame {
        rotation: target.rotation,
        position: target.position,
    }
    .isometry();
    se3::log(&(g * t.inverse())).as_vector()
}

impl System {
    /// The chain at effective length l.
    pub(crate) fn chain(&self, length: f64) -> Chain {
        Chain {
            rod: self.rod,
            model: self.model,
            segments: self.segments,
            length,
        }
    }

    /// How far apart two configurations are: the largest distance between corresponding
    /// centreline points over the rod length, plus the angle between the tip frames \[rad\]
    /// (see `Frame::distance`). A held tip does not move between branches, its shape does.
    pub(crate) fn configuration_distance(&self, a: &State, b: &State) -> f64 {
        let (ka, kb) = (
            self.chain(a.length).forward(&a.q),
            self.chain(b.length).forward(&b.q),
        );
        let shape = ka
            .shape
            .iter()
            .zip(&kb.shape)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max)
            / self.rod.length;
        shape + ka.tip.distance(&kb.tip, self.rod.length)
            - (ka.tip.position - kb.tip.position).norm() / self.rod.length
    }

    /// The straight, unloaded start.
    pub(crate) fn cold_start(&self) -> State {
        let chain = self.chain(self.rod.length);
        State {
            q: DVector::zeros(chain.num_coordinates()),
            reaction: Vector6::zeros(),
            length: self.rod.length,
            boundary: None,
        }
    }

    /// Number of constraint rows.
    fn constraint_rows(&self) -> usize {
        match self.kind {
            Kind::Load => 0,
            Kind::Pose(_) => 6,
            Kind::Pin(_) => 3,
            Kind::Guide(..) => 7,
        }
    }

    fn reference_bending(&self) -> f64 {
        self.rod
            .bending_stiffness_x()
            .max(self.rod.bending_stiffness_y())
    }

    /// The continuation spring: a held tip is tied to its target through a compliance
    /// C_s(λ) = (1 − λ)/λ · C₀, C₀ = diag(L/EI ×3, L³/3EI ×3) (so at λ = ½ the spring is as
    /// stiff as the rod), and the constraint e = 0 becomes e + C_s F = 0. At λ = 1 it is the
    /// exact constraint; below, the equilibrium path is that of a rod pulled towards the
    /// target by a spring, which exists all the way (a plain interpolation of the target can
    /// leave the rod's workspace and ask it to stretch).
    pub(crate) fn spring(&self, lambda: f64) -> Vector6<f64> {
        if lambda >= 1.0 {
            return Vector6::zeros();
        }
        let c = (1.0 - lambda) / lambda.max(1e-12);
        let l = self.rod.length;
        let ei = self.reference_bending();
        let (rot, lin) = (l / ei, l * l * l / (3.0 * ei));
        Vector6::new(rot, rot, rot, lin, lin, lin) * c
    }

    /// Evaluates r(x) at continuation parameter λ (loads and gravity scaled by λ, a held
    /// tip tied to its target through [`System::spring`]).
    pub(crate) fn eval(&self, x: &State, lambda: f64) -> Eval {
        let chain = self.chain(x.length);
        let (stiffness, stiffness_dl) = chain.stiffness();
        let kin = chain.forward(&x.q);
        let scaled_loads = self.loads.scaled(lambda);
        let mut loads = Loads {
            gravity: scaled_loads.gravity,
            mass_per_length: self.loads.mass_per_length,
            ..Loads::default()
        };
        let mut target = None;
        match self.kind {
            Kind::Load => loads = scaled_loads,
            Kind::Pose(t) | Kind::Guide(t, _) => {
                loads.spatial_wrench = x.reaction;
                target = Some(t);
            }
            Kind::Pin(p) => {
                loads.tip_force = x.reaction.fixed_rows::<3>(3).into();
                target = Some(Target {
                    rotation: Matrix3::identity(),
                    position: p,
                });
            }
        }
        let load_state = LoadState::new(&loads, &kin, chain.segment_length());
        let tau = joint_residual(&stiffness, &x.q, &kin, &load_state);
        let mut constraint = DVector::zeros(self.constraint_rows());
        let spring = self.spring(lambda);
        let l = x.length;
        let mut scaled = DVector::zeros(tau.len() + constraint.len());
        for i in 0..tau.len() {
            scaled[i] = tau[i] / stiffness[i];
        }
        let base = tau.len();
        match (self.kind, target) {
            (Kind::Pose(_), Some(t)) | (Kind::Guide(..), Some(t)) => {
                let e = pose_error(&kin.tip, &t) + spring.component_mul(&x.reaction);
                constraint.rows_mut(0, 6).copy_from(&e);
                for &i in active_components(self.model) {
                    scaled[base + i] = if i < 3 { e[i] } else { e[i] / l };
                }
                if let Kind::Guide(..) = self.kind {
                    let z = t.rotation.column(2);
                    let fz = z.dot(&x.reaction.fixed_rows::<3>(3));
                    constraint[6] = fz;
                    scaled[base + 6] = fz * l * l / self.reference_bending();
                }
            }
            (Kind::Pin(_), Some(t)) => {
                let f: Vector3<f64> = x.reaction.fixed_rows::<3>(3).into();
                let c: Vector3<f64> = spring.fixed_rows::<3>(3).into();
                let e = kin.tip.position - t.position + c.component_mul(&f);
                constraint.copy_from(&e);
                for i in 0..3 {
                    if !(self.model.is_planar() && i == 1) {
                        scaled[base + i] = e[i] / l;
                    }
                }
            }
            _ => {}
        }
        let norm = if scaled.iter().all(|v| v.is_finite()) {
            scaled.amax()
        } else {
            f64::INFINITY
        };
        let mut floor = DVector::zeros(scaled.len());
        floor.rows_mut(0, tau.len()).copy_from(&rounding_floor(
            &stiffness,
            &x.q,
            &kin,
            &load_state,
            self.segments,
        ));
        let c = floor_factor(self.segments) * f64::EPSILON;
        for i in base..scaled.len() {
            // pose and pin errors are O(1) rotations and positions over l; the guide's force
            // row scales |f| by l²/EI
            floor[i] = c * (1.0 + kin.tip.position.norm() / l);
        }
        if let Kind::Guide(..) = self.kind {
            let f = x.reaction.fixed_rows::<3>(3).norm();
            floor[base + 6] = c * f * l * l / self.reference_bending();
        }
        Eval {
            chain,
            kin,
            stiffness,
            stiffness_dl,
            loads,
            load_state,
            tau,
            constraint,
            scaled,
            norm,
            floor,
        }
    }

    /// Solves K Y = R with the configured linear solver.
    fn solve_k(&self, ev: &Eval, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
        match self.solver {
            LinearSolver::Structured => {
                Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state).solve(rhs)
            }
            LinearSolver::Dense => {
                let k = dense_tangent(&ev.stiffness, &ev.kin, &ev.loads, &ev.load_state);
                dense_solve(&k, rhs)
            }
        }
    }

    /// The Newton step δx at `ev` (the full step; the caller damps it).
    pub(crate) fn step(&self, x: &State, ev: &Eval, lambda: f64) -> Result<State, SingularMatrix> {
        let spring = self.spring(lambda);
        let n = x.q.len();
        match self.kind {
            Kind::Load => {
                let rhs = DMatrix::from_column_slice(n, 1, ev.tau.as_slice());
                let y = self.solve_k(ev, &rhs)?;
                Ok(State {
                    q: -y.column(0),
                    reaction: Vector6::zeros(),
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Pose(_) => {
                // Y = K⁻¹[Jᵀ | τ]; S = J Y_J; δF = S⁻¹(J Y_τ − e); δθ = Y_J δF − Y_τ
                // (rows and reaction components restricted to the `active` ones).
                let active = active_components(self.model);
                let a = active.len();
                let jt = DMatrix::from_fn(n, a, |i, j| ev.kin.columns[i][active[j]]);
                let e = DVector::from_fn(a, |i, _| ev.constraint[active[i]]);
                let c = DVector::from_fn(a, |i, _| spring[active[i]]);
                let (df, dq) = self.bordered_step(ev, &jt, &e, &c)?;
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Pin(_) => {
                // J_p = Λ(p) J; Y = K⁻¹[J_pᵀ | τ]; S = J_p Y_J; δf = S⁻¹(J_p Y_τ − e).
                let lam: Matrix3x6<f64> = point_velocity_map(&ev.kin.tip.position);
                let active: &[usize] = if self.model.is_planar() {
                    &[0, 2]
                } else {
                    &[0, 1, 2]
                };
                let a = active.len();
                let jpt = DMatrix::from_fn(n, a, |i, j| (lam * ev.kin.columns[i])[active[j]]);
                let e = DVector::from_fn(a, |i, _| ev.constraint[active[i]]);
                let c = DVector::from_fn(a, |i, _| spring[3 + active[i]]);
                let (df, dq) = self.bordered_step(ev, &jpt, &e, &c)?;
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[3 + c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Guide(t, _) => {
                // [S, j_l − J Y_l; (0, z_g)ᵀ, 0] [δF; δl] = [J Y_τ − e; −z_gᵀ f], then
                // δθ = Y_J δF − Y_l δl − Y_τ, with Y = K⁻¹[Jᵀ | ∂τ/∂l | τ].
                let l = x.length;
                let active = active_components(self.model);
                let a = active.len();
                let jt = DMatrix::from_fn(n, a, |i, j| ev.kin.columns[i][active[j]]);
                let tau_l = self.length_derivative(x, ev);
                let mut rhs = DMatrix::zeros(n, a + 2);
                rhs.columns_mut(0, a).copy_from(&jt);
                rhs.set_column(a, &tau_l);
                rhs.set_column(a + 1, &ev.tau);
                let y = self.solve_k(ev, &rhs)?;
                let jy = jt.transpose() * &y; // a × (a + 2)
                let jl = stack(&Vector3::zeros(), &(ev.kin.tip.position / l));
                let z = t.rotation.column(2);
                let mut mat = DMatrix::zeros(a + 1, a + 1);
                let mut b = DVector::zeros(a + 1);
                for i in 0..a {
                    for j in 0..a {
                        mat[(i, j)] = jy[(i, j)];
                    }
                    mat[(i, i)] += spring[active[i]];
                    mat[(i, a)] = jl[active[i]] - jy[(i, a)];
                    b[i] = jy[(i, a + 1)] - ev.constraint[active[i]];
                    if active[i] >= 3 {
                        mat[(a, i)] = z[active[i] - 3];
                    }
                }
                b[a] = -ev.constraint[6];
                let sol = mat.lu().solve(&b).ok_or(SingularMatrix::Constraint)?;
                let df = sol.rows(0, a);
                let dl = sol[a];
                let dq = y.columns(0, a) * df - y.column(a) * dl - y.column(a + 1);
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: dl,
                    boundary: None,
                })
            }
        }
    }

    /// The bordered step for K δθ − Aᵀ δλ = −τ, A δθ + C δλ = −e (C diagonal, the
    /// continuation spring): with Y = K⁻¹\[Aᵀ | τ\], δλ = (A Y_A + C)⁻¹ (A Y_τ − e) and
    /// δθ = Y_A δλ − Y_τ.
    fn bordered_step(
        &self,
        ev: &Eval,
        at: &DMatrix<f64>,
        e: &DVector<f64>,
        spring: &DVector<f64>,
    ) -> Result<(DVector<f64>, DVector<f64>), SingularMatrix> {
        let (n, a) = at.shape();
        let mut rhs = DMatrix::zeros(n, a + 1);
        rhs.columns_mut(0, a).copy_from(at);
        rhs.set_column(a, &ev.tau);
        let y = self.solve_k(ev, &rhs)?;
        let ay = at.transpose() * &y;
        let s = ay.columns(0, a) + DMatrix::from_diagonal(spring);
        let rhs_small = ay.column(a) - e;
        let dl = s.lu().solve(&rhs_small).ok_or(SingularMatrix::Constraint)?;
        let dq = y.columns(0, a) * &dl - y.column(a);
        Ok((dl, dq))
    }

    /// ∂τ/∂l: the chain at length l is the l-scaled copy of the unit chain, so ω′ is fixed,
    /// v′ ∝ l, the weights' moments ∝ l² and their forces ∝ l \[CZ18 appendix B, eq. 33\]:
    /// ∂τ_k/∂l = ∂k_k/∂l θ_k − v′_k·f_k/l − ξ′_kᵀ\[2 M_w/l; f_w/l\].
    pub(crate) fn length_derivative(&self, x: &State, ev: &Eval) -> DVector<f64> {
        let l = x.length;
        let mut out = ev.stiffness_dl.component_mul(&x.q);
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
        out
    }

    /// The step scaled so that no rotation coordinate moves more than `max_rot` and no
    /// strain more than 1e-2, and the length by at most 20 %.
    pub(crate) fn step_cap(&self, x: &State, dx: &State, max_rot: f64) -> f64 {
        let chain = self.chain(x.length);
        let mut scale: f64 = 1.0;
        for b in chain.blocks() {
            let limit = match b.kind {
                BlockKind::Prismatic(_) => 1e-2,
                _ => max_rot,
            };
            for i in 0..b.dim() {
                let d = dx.q[b.start + i].abs();
                if d > limit {
                    scale = scale.min(limit / d);
                }
            }
        }
        if dx.length.abs() > 0.2 * x.length {
            scale = scale.min(0.2 * x.length / dx.length.abs());
        }
        scale
    }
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
