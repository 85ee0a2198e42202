//! The residual r(x) of a system at one state, and the rounding floor of each of its rows.

use nalgebra::{DVector, Matrix3, Vector3, Vector6};

use super::super::loads::{LoadState, Loads};
use super::super::report::State;
use super::{active_components, Kind, System, Target};
use crate::math::se3;
use crate::rod::chain::{Frame, Kinematics};
use crate::rod::Chain;

/// The system evaluated at one x (`Default`: empty, to be filled by `System::eval_into`).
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
    /// The joint coordinates q evaluated at (with `chain`'s length and `loads`, what the
    /// joint rows depend on).
    q: DVector<f64>,
    /// ‖·‖∞ of the joint rows of `scaled` (∞ when one is not finite).
    joint_norm: f64,
    /// Whether the joint rows are those of `System::eval_into` at (`q`, `chain`, `loads`),
    /// unchanged since (cleared by [`Eval::add_tip_wrench`]).
    reusable: bool,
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
    floor: &mut DVector<f64>,
) {
    let c = floor_factor(elements) * f64::EPSILON;
    for block in &kin.blocks {
        let f = load_state.joint_wrench(block.element).abs();
        for i in 0..block.dim() {
            let j = block.start + i;
            let k = stiffness[j];
            let magnitude = (k * q[j]).abs() + kin.columns[j].abs().dot(&f);
            floor[j] = c * magnitude / k;
        }
    }
}

impl Default for Eval {
    fn default() -> Self {
        let rod = crate::rod::Rod {
            length: 1.0,
            section: crate::rod::Section::circle(1.0),
            material: crate::rod::Material {
                youngs_modulus: 1.0,
                shear_modulus: 1.0,
                density: 0.0,
            },
        };
        Self {
            chain: Chain::new(rod, crate::rod::ElementModel::Planar, 0),
            kin: Kinematics::default(),
            stiffness: DVector::zeros(0),
            stiffness_dl: DVector::zeros(0),
            loads: Loads::default(),
            load_state: LoadState::default(),
            tau: DVector::zeros(0),
            constraint: DVector::zeros(0),
            scaled: DVector::zeros(0),
            norm: f64::INFINITY,
            floor: DVector::zeros(0),
            q: DVector::zeros(0),
            joint_norm: f64::INFINITY,
            reusable: false,
        }
    }
}

impl Eval {
    /// The energy Hessian in body coordinates at this evaluation, block tridiagonal
    /// (`energy::assemble`, `docs/solver.md` §2), into `out`.
    pub(crate) fn assemble_hessian<const D: usize>(
        &self,
        q: &DVector<f64>,
        out: &mut super::super::block_tridiagonal::BlockTridiagonal<D>,
    ) {
        super::super::energy::assemble_hessian::<D>(
            &self.chain,
            &self.kin,
            &self.stiffness,
            &self.load_state,
            q,
            out,
        );
    }

    /// Adds a constant spatial wrench w (about B's origin) on the tip to an evaluation of a
    /// load problem (no constraint rows): τ_i −= ξ′_iᵀw, the loads, the scaled residual and
    /// its rounding floor follow. (The continuation spring of energy descent is such a
    /// wrench, known only once the tip pose is.)
    pub(crate) fn add_tip_wrench(&mut self, w: &Vector6<f64>, q: &DVector<f64>, elements: usize) {
        self.reusable = false;
        self.loads.spatial_wrench += w;
        self.load_state.tip += w;
        for (i, column) in self.kin.columns.iter().enumerate() {
            self.tau[i] -= column.dot(w);
            self.scaled[i] = self.tau[i] / self.stiffness[i];
        }
        self.norm = if self.scaled.iter().all(|v| v.is_finite()) {
            self.scaled.amax()
        } else {
            f64::INFINITY
        };
        rounding_floor(
            &self.stiffness,
            q,
            &self.kin,
            &self.load_state,
            elements,
            &mut self.floor,
        );
    }

    /// ½‖scaled‖², the line-search merit.
    pub(crate) fn merit(&self) -> f64 {
        0.5 * self.scaled.norm_squared()
    }

    /// Whether every row is within `tolerance` of zero, above its rounding floor:
    /// |r_i| ≤ tolerance + floor_i.
    pub(crate) fn converged(&self, tolerance: f64) -> bool {
        rows_converged(self.norm, &self.scaled, &self.floor, tolerance)
    }
}

/// The convergence test of a scaled residual with its rounding floor (`norm` = ‖scaled‖∞,
/// ∞ when not finite): every row |r_i| ≤ tolerance + floor_i. The equilibrium and the
/// contact iterations share it.
pub(crate) fn rows_converged(
    norm: f64,
    scaled: &DVector<f64>,
    floor: &DVector<f64>,
    tolerance: f64,
) -> bool {
    norm.is_finite()
        && scaled
            .iter()
            .zip(floor.iter())
            .all(|(r, f)| r.abs() <= tolerance + f)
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
    /// Evaluates r(x) at continuation parameter λ (loads and gravity scaled by λ, a held
    /// tip tied to its target through [`System::spring`]).
    pub(crate) fn eval(&self, x: &State, lambda: f64) -> Eval {
        let mut out = Eval::default();
        self.eval_into(x, lambda, &mut out);
        out
    }

    /// [`System::eval`] into `out`, reusing its storage (no allocation once it has this
    /// system's size); the joint stiffnesses are kept when `out` was evaluated on the same
    /// chain.
    pub(crate) fn eval_into(&self, x: &State, lambda: f64, out: &mut Eval) {
        let (loads, target) = self.loads_at(x, lambda);
        self.eval_joints(x, loads, out);
        self.eval_constraint(x, lambda, target, out);
    }

    /// [`System::eval_into`], the joint rows kept when `out` already holds them at x's q and
    /// length under the same loads (kinematics, τ and its rounding floor depend on nothing
    /// else): then only the constraint rows are evaluated, against this system's target. A
    /// warm engine step re-reads the last step's final evaluation this way, its ends moved
    /// but its shape not yet.
    pub(crate) fn eval_reusing(&self, x: &State, lambda: f64, out: &mut Eval) {
        let (loads, target) = self.loads_at(x, lambda);
        let same =
            out.reusable && out.chain == self.chain(x.length) && out.loads == loads && out.q == x.q;
        if !same {
            self.eval_joints(x, loads, out);
        }
        self.eval_constraint(x, lambda, target, out);
    }

    /// The loads on the chain at x and λ (a held tip's reaction among them) and the target
    /// of a held tip.
    fn loads_at(&self, x: &State, lambda: f64) -> (Loads, Option<Target>) {
        let scaled_loads = self.loads.scaled(lambda);
        let mut loads = Loads {
            gravity: scaled_loads.gravity,
            mass_per_length: self.loads.mass_per_length,
            ..Loads::default()
        };
        let mut target = None;
        match self.kind {
            Kind::Load => loads = scaled_loads,
            Kind::Pose(t) | Kind::Guide { target: t, .. } => {
                loads.spatial_wrench = x.reaction;
                target = Some(t);
            }
            Kind::Pin(p) => {
                loads.tip_force = x.reaction.fixed_rows::<3>(3).into();
                target = Some(Target {
                    rotation: Matrix3::identity(),
                    position: p,
                    rotation_vector: None,
                });
            }
        }
        (loads, target)
    }

    /// The joint rows: kinematics, τ = K_θθ − [ξ′_kᵀF_k]_k, τ_i/k_i and their rounding floor
    /// (see [`rounding_floor`]), in one pass over the blocks.
    fn eval_joints(&self, x: &State, loads: Loads, out: &mut Eval) {
        let chain = self.chain(x.length);
        let n = chain.num_coordinates();
        if out.chain != chain || out.stiffness.len() != n || out.stiffness_dl.len() != n {
            chain.stiffness_into(&mut out.stiffness, &mut out.stiffness_dl);
        }
        chain.forward_into(&x.q, &mut out.kin);
        out.chain = chain;
        out.loads = loads;
        out.load_state
            .update(&loads, &out.kin, chain.segment_length());
        let size = n + self.constraint_rows();
        for v in [&mut out.tau, &mut out.q] {
            if v.len() != n {
                *v = DVector::zeros(n);
            }
        }
        for v in [&mut out.scaled, &mut out.floor] {
            if v.len() != size {
                *v = DVector::zeros(size);
            }
        }
        out.q.copy_from(&x.q);
        let Eval {
            kin,
            stiffness,
            load_state,
            tau,
            scaled,
            floor,
            ..
        } = out;
        let c = floor_factor(self.segments) * f64::EPSILON;
        let mut norm: f64 = 0.0;
        for block in &kin.blocks {
            let f = load_state.joint_wrench(block.element);
            let fa = f.abs();
            for j in block.start..block.start + block.dim() {
                let (k, column) = (stiffness[j], &kin.columns[j]);
                let kq = k * x.q[j];
                tau[j] = kq - column.dot(&f);
                let r = tau[j] / k;
                scaled[j] = r;
                floor[j] = c * (kq.abs() + column.abs().dot(&fa)) / k;
                norm = if r.is_finite() {
                    norm.max(r.abs())
                } else {
                    f64::INFINITY
                };
            }
        }
        out.joint_norm = norm;
        out.reusable = true;
    }

    /// The constraint rows (pose, pin or guide errors, the spring of λ < 1 included), their
    /// rounding floor and the residual's norm, on joint rows already in `out`.
    fn eval_constraint(&self, x: &State, lambda: f64, target: Option<Target>, out: &mut Eval) {
        let rows = self.constraint_rows();
        let Eval {
            kin,
            tau,
            constraint,
            scaled,
            floor,
            ..
        } = out;
        if constraint.len() != rows {
            *constraint = DVector::zeros(rows);
        }
        let base = tau.len();
        scaled.rows_mut(base, rows).fill(0.0);
        floor.rows_mut(base, rows).fill(0.0);
        let spring = self.spring(lambda);
        let l = x.length;
        match (self.kind, target) {
            (Kind::Pose(_), Some(t)) | (Kind::Guide { .. }, Some(t)) => {
                let e = pose_error(&kin.tip, &t) + spring.component_mul(&x.reaction);
                constraint.rows_mut(0, 6).copy_from(&e);
                for &i in active_components(self.model) {
                    scaled[base + i] = if i < 3 { e[i] } else { e[i] / l };
                }
                if let Kind::Guide { .. } = self.kind {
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
        let rows_norm = scaled.rows(base, rows);
        out.norm = if out.joint_norm.is_finite() && rows_norm.iter().all(|v| v.is_finite()) {
            out.joint_norm.max(rows_norm.amax())
        } else {
            f64::INFINITY
        };
        let c = floor_factor(self.segments) * f64::EPSILON;
        for i in base..scaled.len() {
            // pose and pin errors are O(1) rotations and positions over l; the guide's force
            // row scales |f| by l²/EI
            floor[i] = c * (1.0 + kin.tip.position.norm() / l);
        }
        if let Kind::Guide { .. } = self.kind {
            let f = x.reaction.fixed_rows::<3>(3).norm();
            floor[base + 6] = c * f * l * l / self.reference_bending();
        }
    }
}
