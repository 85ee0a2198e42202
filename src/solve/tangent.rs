//! The joint residual τ(θ) and the Newton matrix K = ∂τ/∂θ = K_θ + K_J + K_F \[CZ18 eq. 17\]
//! in the block semiseparable form that makes one Newton iteration O(N) \[design §6\].
//!
//! For joints k, j in blocks b(k), b(j) (a block is one element's rotation or its strains):
//! - b(j) < b(k): K\[k\]\[j\] = (ad_{ξ′_k}ᵀ F^d_k + G_kᵀ ω′_k)ᵀ ξ′_j, with F^d the dead part of
//!   the joint wrench and G the dead-force gradient of [`LoadState::dead_gradient`]
//!   (K_J of eq. 18 plus the dead-load K_F; the follower part of K_J cancels against K_F);
//! - b(j) > b(k): K\[k\]\[j\] = −(ad_{ξ′_k}ᵀ F^f)ᵀ ξ′_j + ω′_kᵀ G_j ξ′_j (follower and dead K_F);
//! - b(j) = b(k): a dense block that also holds −∂(J_l(φ)ᵀ μ)/∂φ for a spherical joint.
//!
//! So K = D + tril(P Ξᵀ) + triu(R Hᵀ) with block generators of rank 6 and 9.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Matrix6x3, SMatrix, Vector3, Vector6};

use super::loads::LoadState;
use crate::math::se3::{ad_mul, ad_t_mul, split};
use crate::math::so3;
use crate::rod::chain::Kinematics;
use crate::rod::model::BlockKind;

/// τ = K_θ θ − \[ξ′_kᵀ F_k\]_k, the joints' unbalanced torques (eq. 12, summed over the chain).
pub fn joint_residual(
    stiffness: &DVector<f64>,
    q: &DVector<f64>,
    kin: &Kinematics,
    loads: &LoadState,
) -> DVector<f64> {
    let mut tau = DVector::zeros(q.len());
    joint_residual_into(stiffness, q, kin, loads, &mut tau);
    tau
}

/// [`joint_residual`] into `tau` (resized to N if needed).
pub(crate) fn joint_residual_into(
    stiffness: &DVector<f64>,
    q: &DVector<f64>,
    kin: &Kinematics,
    loads: &LoadState,
    tau: &mut DVector<f64>,
) {
    if tau.len() != q.len() {
        *tau = DVector::zeros(q.len());
    }
    tau.copy_from(stiffness);
    tau.component_mul_assign(q);
    for block in &kin.blocks {
        let f = loads.joint_wrench(block.element);
        for i in 0..block.dim() {
            tau[block.start + i] -= kin.columns[block.start + i].dot(&f);
        }
    }
}

/// The generators of one block row and column of K (unused columns, for blocks of fewer
/// than three coordinates, are zero, with 1 on the diagonal).
#[derive(Clone, Debug)]
pub struct BlockTangent {
    /// Index of the block's first coordinate.
    pub start: usize,
    /// Number of coordinates (1 to 3).
    pub dim: usize,
    /// The diagonal block K\[b\]\[b\].
    pub diag: Matrix3<f64>,
    /// ξ′ of the block's joints (the column generator of the lower part).
    pub cols: Matrix6x3<f64>,
    /// P_b, the row generator of the lower part: K\[b\]\[j\] = P_bᵀ ξ′_j.
    pub lower_row: Matrix6x3<f64>,
    /// R_b, the row generator of the upper part: K\[b\]\[j\] = R_bᵀ H_j.
    pub upper_row: SMatrix<f64, 9, 3>,
    /// H_b = \[ξ′_b; G ξ′_b\], the column generator of the upper part.
    pub upper_col: SMatrix<f64, 9, 3>,
}

/// K = ∂τ/∂θ in generator form.
#[derive(Clone, Debug, Default)]
pub struct Tangent {
    /// One entry per block, in chain order.
    pub blocks: Vec<BlockTangent>,
    /// N, the number of coordinates.
    pub size: usize,
    /// Which parts of the upper generators are non-zero: (follower rows 0–5, dead rows 6–8).
    pub upper_parts: (bool, bool),
}

impl Tangent {
    /// Assembles the generators at the kinematics `kin` under `loads`.
    pub fn new(stiffness: &DVector<f64>, kin: &Kinematics, loads: &LoadState) -> Self {
        let mut t = Self::default();
        t.assemble(stiffness, kin, loads);
        t
    }

    /// [`Tangent::new`] into `self`, reusing its storage (no allocation once it has held a
    /// tangent of as many blocks).
    pub(crate) fn assemble(
        &mut self,
        stiffness: &DVector<f64>,
        kin: &Kinematics,
        loads: &LoadState,
    ) {
        let follower = loads.follower;
        let follower_active = follower.iter().any(|v| *v != 0.0);
        let dead = loads
            .dead_gradient
            .iter()
            .any(|g| g.iter().any(|v| *v != 0.0));
        // each block written in place (a block is ~800 bytes: built aside and moved in, it
        // was a copy per block)
        self.blocks.resize_with(kin.blocks.len(), || BlockTangent {
            start: 0,
            dim: 0,
            diag: Matrix3::identity(),
            cols: Matrix6x3::zeros(),
            lower_row: Matrix6x3::zeros(),
            upper_row: SMatrix::zeros(),
            upper_col: SMatrix::zeros(),
        });
        for (t, block) in self.blocks.iter_mut().zip(kin.blocks.iter()) {
            let e = block.element;
            let f_total = loads.joint_wrench(e);
            let f_dead = f_total - follower;
            let g = &loads.dead_gradient[e];
            let dim = block.dim();
            t.start = block.start;
            t.dim = dim;
            t.diag = Matrix3::identity();
            // the block's own columns are all written below; only the unused ones are zeroed
            for c in dim..3 {
                t.cols.column_mut(c).fill(0.0);
                t.lower_row.column_mut(c).fill(0.0);
                t.upper_row.column_mut(c).fill(0.0);
                t.upper_col.column_mut(c).fill(0.0);
            }
            let mut gx = [Vector3::zeros(); 3];
            for (i, gxi) in gx.iter_mut().enumerate().take(dim) {
                let xi = kin.columns[block.start + i];
                let (w, _) = split(&xi);
                // no dead-force gradient (a clamped tip with no weight): its terms are zero
                let mut lower = Vector6::zeros();
                if dead {
                    *gxi = g * xi;
                    lower = g.transpose() * w;
                }
                t.cols.set_column(i, &xi);
                let mut r = SMatrix::<f64, 9, 1>::zeros();
                if follower_active {
                    lower += ad_t_mul(&xi, &f_dead);
                    r.fixed_rows_mut::<6>(0)
                        .copy_from(&(-ad_t_mul(&xi, &follower)));
                } else {
                    lower += ad_t_mul(&xi, &f_total);
                }
                t.lower_row.set_column(i, &lower);
                r.fixed_rows_mut::<3>(6).copy_from(&w);
                t.upper_row.set_column(i, &r);
                let mut h = SMatrix::<f64, 9, 1>::zeros();
                h.fixed_rows_mut::<6>(0).copy_from(&xi);
                h.fixed_rows_mut::<3>(6).copy_from(gxi);
                t.upper_col.set_column(i, &h);
            }
            // follower and dead K_F inside the block: (ad_{ξ′_j} ξ′_i)ᵀ F^f + ω′_iᵀ G ξ′_j
            // (zero without either: the diagonal is then K_θ alone, set above)
            for i in (0..dim).filter(|_| dead || follower_active) {
                let xi = kin.columns[block.start + i];
                let (w, _) = split(&xi);
                for (j, gxj) in gx.iter().enumerate().take(dim) {
                    let mut kij = w.dot(gxj);
                    if follower_active {
                        kij += ad_mul(&kin.columns[block.start + j], &xi).dot(&follower);
                    }
                    t.diag[(i, j)] = kij;
                }
            }
            for i in 0..dim {
                t.diag[(i, i)] = if dead || follower_active {
                    t.diag[(i, i)] + stiffness[block.start + i]
                } else {
                    stiffness[block.start + i]
                };
            }
            if block.kind == BlockKind::Spherical {
                // K_J inside a spherical joint: −∂(J_l(φ)ᵀ μ)/∂φ, μ = R_Gᵀ (m − p_G × f).
                let frame = &kin.joint_frames[e];
                let (m, f) = split(&f_total);
                let mu = frame.rotation.transpose() * (m - frame.position.cross(&f));
                t.diag -= so3::left_jacobian_t_derivative(&kin.rotation_vectors[e], &mu);
            }
        }
        self.size = stiffness.len();
        self.upper_parts = (follower_active, dead);
    }

    /// Adds JᵀMJ to the assembled K: K\[k\]\[j\] += ξ′_kᵀ M ξ′_j for every pair, M a
    /// symmetric 6 × 6 matrix on tip twists (a spring on the tip's pose, the regularisation
    /// of a held tip's step in `System::step_into`). Below and above the diagonal it is a
    /// generator term, M ξ′_k in P_k and in the first six rows of R_k against H_j's ξ′_j.
    pub(crate) fn add_tip_spring(&mut self, m: &Matrix6<f64>) {
        for t in &mut self.blocks {
            let mut mx = Matrix6x3::zeros();
            for i in 0..t.dim {
                mx.set_column(i, &(m * t.cols.column(i)));
            }
            let own = t.cols.transpose() * mx;
            for i in 0..t.dim {
                for j in 0..t.dim {
                    t.diag[(i, j)] += own[(i, j)];
                }
            }
            t.lower_row += mx;
            let mut upper = t.upper_row.fixed_rows_mut::<6>(0);
            upper += mx;
        }
        self.upper_parts.0 = true;
    }

    /// K x, in O(N).
    pub fn apply(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut y = DVector::zeros(self.size);
        let mut s = Vector6::zeros();
        for b in &self.blocks {
            let xb = self.block_of(b, x);
            let yb = b.diag * xb + b.lower_row.transpose() * s;
            y.rows_mut(b.start, b.dim).copy_from(&yb.rows(0, b.dim));
            s += b.cols * xb;
        }
        let mut t = SMatrix::<f64, 9, 1>::zeros();
        for b in self.blocks.iter().rev() {
            let xb = self.block_of(b, x);
            let yb = b.upper_row.transpose() * t;
            let mut rows = y.rows_mut(b.start, b.dim);
            rows += yb.rows(0, b.dim);
            t += b.upper_col * xb;
        }
        y
    }

    fn block_of(&self, b: &BlockTangent, x: &DVector<f64>) -> Vector3<f64> {
        let mut xb = Vector3::zeros();
        xb.rows_mut(0, b.dim).copy_from(&x.rows(b.start, b.dim));
        xb
    }
}

impl Tangent {
    /// The dense N×N matrix the generators describe, in O(N²) (for stability checks).
    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(self.size, self.size);
        for (bi, b) in self.blocks.iter().enumerate() {
            for (bj, c) in self.blocks.iter().enumerate() {
                let block = match bi.cmp(&bj) {
                    std::cmp::Ordering::Greater => b.lower_row.transpose() * c.cols,
                    std::cmp::Ordering::Less => b.upper_row.transpose() * c.upper_col,
                    std::cmp::Ordering::Equal => b.diag,
                };
                k.view_mut((b.start, c.start), (b.dim, c.dim))
                    .copy_from(&block.view((0, 0), (b.dim, c.dim)));
            }
        }
        k
    }
}
