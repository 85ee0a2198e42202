//! The joint-coordinate Newton step with point rows (contacts) and a held tip's rows as one
//! block-tridiagonal system over the elements, augmented with the node twists and the
//! internal wrenches \[docs/solver.md §5.3.1\].
//!
//! The step of a problem with rows on material points solves
//!
//! ```text
//! K δθ − Vᵀ (D z + N δλ) − Bᵀ δF = r,    z = V δθ,
//! A_z z + A_λ δλ = c,                    B δθ + C δF = −e,
//! ```
//!
//! (`solve::contact::step`; V the rows of the points, D their curvature blocks, N the
//! force directions, A the contact rows, B = L J the tip's rows). Every row of V is a sum
//! of point velocities Λ(x)ξ′_j over the joints proximal to the point, so for the last
//! element q whose joints move it, V_c δθ = M_c s_q + V_c,q δθ_q with s_q = Σ_{j<q} ξ′_j δθ_j
//! the twist of element q's proximal end (its node's motion: δp = v + ω × p) and V_c,q
//! element q's own columns. Likewise Vᵀ y and Bᵀ δF reach joint j through
//! ξ′_jᵀ ω_e, ω_e = Lᵀ δF + Σ_{c: q_c > e} M_cᵀ y_c the wrench carried across element e's
//! distal end (the internal force and moment). K = D + tril(P Ξᵀ) + triu(R Hᵀ)
//! (`solve::tangent`) needs the same prefix s and the suffix t_e = Σ_{j in elements > e} H_j δθ_j.
//! With x_e = (δθ_e, s_e, t_e, ω_e, z_c, δλ_c for the points of element e), the recurrences
//!
//! ```text
//! s_e − s_{e−1} − Ξ_{e−1} δθ_{e−1} = 0,   s_0 = 0,
//! t_e − t_{e+1} − H_{e+1} δθ_{e+1} = 0,   t_{n−1} = 0,
//! ω_e − ω_{e+1} − Σ_{q_c = e+1} M_cᵀ (D_c z_c + N_c δλ_c) = 0,   ω_{n−1} = Lᵀ δF,
//! D_e δθ_e + (K inside element e) + P_eᵀ s_e + R_eᵀ t_e − Ξ_eᵀ ω_e − Σ_{q_c = e} V_c,eᵀ y_c = r_e,
//! z_c − M_c s_e − V_c,e δθ_e = 0,        A_z z_c + A_λ δλ_c = c_c,
//! ```
//!
//! and, after the last element, s_n's recurrence and the tip's rows L s_n + C δF = −e, make
//! a block-tridiagonal matrix with one block per element: an exact rewriting of the same
//! linear system (the same step to rounding), factored by [`BlockLu`] in O(n·m³), m the
//! element block's size (10 planar, 18–27 spatial, plus 3–10 per point), independent of
//! how many elements carry points. A planar chain uses only the
//! in-plane twist and wrench components (ω_y, v_x, v_z).

use nalgebra::{DMatrix, DVector, Dim, Matrix, Storage};

use super::super::structured::SingularMatrix;
use super::super::tangent::Tangent;
use super::block_lu::BlockLu;
use crate::rod::chain::Kinematics;

/// The rows of one material point (a contact candidate) in the step.
#[derive(Clone, Debug)]
pub(crate) struct PointRows {
    /// q, the last element whose joints move the point.
    pub(crate) element: usize,
    /// M_c (rows × 6): the rows' map of the twist of element q's proximal end.
    pub(crate) twist: DMatrix<f64>,
    /// V_c,q (rows × dofs): the rows' columns of element q's joints.
    pub(crate) local: DMatrix<f64>,
    /// D_c (rows × rows).
    pub(crate) curvature: DMatrix<f64>,
    /// N_c (rows × m_c): the directions of the point's force unknowns.
    pub(crate) forces: DMatrix<f64>,
    /// A_z (m_c × rows).
    pub(crate) row_z: DMatrix<f64>,
    /// A_λ (m_c × m_c).
    pub(crate) row_force: DMatrix<f64>,
    /// c (m_c).
    pub(crate) rhs: DVector<f64>,
}

/// The tip's rows L s_n + C δF = −e (a × 6, a, a); a = 0 for no held tip.
#[derive(Clone, Debug)]
pub(crate) struct TipRows {
    pub(crate) map: DMatrix<f64>,
    pub(crate) spring: DVector<f64>,
    pub(crate) residual: DVector<f64>,
}

/// The step: δθ, δλ_c per point, and δF.
#[derive(Clone, Debug)]
pub(crate) struct PointStep {
    pub(crate) dq: DVector<f64>,
    pub(crate) forces: Vec<DVector<f64>>,
    pub(crate) reaction: DVector<f64>,
}

/// The rows `rows` and first `cols` columns of `m`.
fn sub<R: Dim, C: Dim, S: Storage<f64, R, C>>(
    m: &Matrix<f64, R, C, S>,
    rows: &[usize],
    cols: usize,
) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols, |i, j| m[(rows[i], j)])
}

const SPATIAL: [usize; 6] = [0, 1, 2, 3, 4, 5];
const PLANAR: [usize; 3] = [1, 3, 5];

/// Where each unknown (and row) of element e's block starts.
struct Layout {
    dofs: usize,
    k: usize,
    r: usize,
    /// Per element, its points' indices and the offset of each point's z_c.
    points: Vec<Vec<(usize, usize)>>,
    sizes: Vec<usize>,
}

impl Layout {
    fn s(&self) -> usize {
        self.dofs
    }
    fn t(&self) -> usize {
        self.dofs + self.k
    }
    fn w(&self) -> usize {
        self.dofs + self.k + self.r
    }
}

/// Solves the step above. `r` is the joint rows' right-hand side; `planar` selects the
/// in-plane twist components.
pub(crate) fn solve_point_step(
    tangent: &Tangent,
    kin: &Kinematics,
    dofs: usize,
    planar: bool,
    r: &DVector<f64>,
    points: &[PointRows],
    tip: &TipRows,
) -> Result<PointStep, SingularMatrix> {
    let comps: &[usize] = if planar { &PLANAR } else { &SPATIAL };
    let rows_t: &[usize] = match tangent.upper_parts {
        (false, false) => &[],
        (false, true) => &[6, 7, 8],
        (true, false) => &[0, 1, 2, 3, 4, 5],
        (true, true) => &[0, 1, 2, 3, 4, 5, 6, 7, 8],
    };
    let elements = tangent.size / dofs;
    let (k, rr, a) = (comps.len(), rows_t.len(), tip.map.nrows());
    let mut layout = Layout {
        dofs,
        k,
        r: rr,
        points: vec![Vec::new(); elements],
        sizes: vec![dofs + 2 * k + rr; elements],
    };
    for (i, p) in points.iter().enumerate() {
        let e = p.element;
        layout.points[e].push((i, layout.sizes[e]));
        layout.sizes[e] += p.twist.nrows() + p.forces.ncols();
    }
    layout.sizes.push(k + a);
    let sizes = layout.sizes.clone();
    let mut diag: Vec<DMatrix<f64>> = sizes.iter().map(|&m| DMatrix::zeros(m, m)).collect();
    let mut upper: Vec<DMatrix<f64>> = (0..elements)
        .map(|e| DMatrix::zeros(sizes[e], sizes[e + 1]))
        .collect();
    let mut lower: Vec<DMatrix<f64>> = (0..elements)
        .map(|e| DMatrix::zeros(sizes[e + 1], sizes[e]))
        .collect();
    let mut rhs: Vec<DVector<f64>> = sizes.iter().map(|&m| DVector::zeros(m)).collect();
    // the blocks of each element, in chain order
    let mut of_element: Vec<Vec<usize>> = vec![Vec::new(); elements];
    for (b, block) in kin.blocks.iter().enumerate() {
        of_element[block.element].push(b);
    }
    let (s0, t0, w0) = (layout.s(), layout.t(), layout.w());
    for e in 0..elements {
        // where s_{e+1}'s recurrence sits in the next block (the last block has no joints)
        let next_s = if e + 1 < elements { s0 } else { 0 };
        let a_e = &mut diag[e];
        for &b in &of_element[e] {
            let tb = &tangent.blocks[b];
            let (ob, d) = (tb.start - e * dofs, tb.dim);
            a_e.view_mut((ob, ob), (d, d))
                .copy_from(&tb.diag.view((0, 0), (d, d)));
            for &b2 in of_element[e].iter().filter(|&&b2| b2 != b) {
                let t2 = &tangent.blocks[b2];
                let o2 = t2.start - e * dofs;
                let kij = if b2 < b {
                    DMatrix::from_column_slice(
                        3,
                        3,
                        (tb.lower_row.transpose() * t2.cols).as_slice(),
                    )
                } else {
                    sub(&tb.upper_row, rows_t, 3).transpose() * sub(&t2.upper_col, rows_t, 3)
                };
                a_e.view_mut((ob, o2), (d, t2.dim))
                    .copy_from(&kij.view((0, 0), (d, t2.dim)));
            }
            let p = sub(&tb.lower_row, comps, d);
            a_e.view_mut((ob, s0), (d, k)).copy_from(&p.transpose());
            let rt = sub(&tb.upper_row, rows_t, d);
            a_e.view_mut((ob, t0), (d, rr)).copy_from(&rt.transpose());
            let xi = sub(&tb.cols, comps, d);
            a_e.view_mut((ob, w0), (d, k)).copy_from(&(-xi.transpose()));
            rhs[e].rows_mut(ob, d).copy_from(&r.rows(tb.start, d));
            for &(i, at) in &layout.points[e] {
                let pt = &points[i];
                let vt = pt.local.columns(ob, d).transpose();
                let rows = pt.twist.nrows();
                a_e.view_mut((ob, at), (d, rows))
                    .copy_from(&(-&vt * &pt.curvature));
                a_e.view_mut((ob, at + rows), (d, pt.forces.ncols()))
                    .copy_from(&(-&vt * &pt.forces));
            }
            // s_{e+1}'s recurrence: −Ξ_e δθ_e; t_{e−1}'s: −H_e δθ_e
            lower[e].view_mut((next_s, ob), (k, d)).copy_from(&(-&xi));
            if e > 0 {
                let h = sub(&tb.upper_col, rows_t, d);
                upper[e - 1].view_mut((t0, ob), (rr, d)).copy_from(&(-h));
            }
        }
        // s_e − s_{e−1} − … = 0 (s_0 = 0)
        a_e.view_mut((s0, s0), (k, k)).fill_with_identity();
        let eye = DMatrix::<f64>::identity(k, k);
        lower[e].view_mut((next_s, s0), (k, k)).copy_from(&(-&eye));
        // t_e − t_{e+1} − … = 0 (t_{n−1} = 0)
        a_e.view_mut((t0, t0), (rr, rr)).fill_with_identity();
        // ω_e − ω_{e+1} − Σ M_cᵀ y_c = 0 (ω_{n−1} = Lᵀ δF)
        a_e.view_mut((w0, w0), (k, k)).fill_with_identity();
        if e + 1 < elements {
            upper[e]
                .view_mut((t0, t0), (rr, rr))
                .copy_from(&(-DMatrix::identity(rr, rr)));
            upper[e].view_mut((w0, w0), (k, k)).copy_from(&(-&eye));
            for &(i, at) in &layout.points[e + 1] {
                let pt = &points[i];
                let m = DMatrix::from_fn(pt.twist.nrows(), k, |r, c| pt.twist[(r, comps[c])]);
                let rows = pt.twist.nrows();
                upper[e]
                    .view_mut((w0, at), (k, rows))
                    .copy_from(&(-m.transpose() * &pt.curvature));
                upper[e]
                    .view_mut((w0, at + rows), (k, pt.forces.ncols()))
                    .copy_from(&(-m.transpose() * &pt.forces));
            }
        } else {
            let l = DMatrix::from_fn(a, k, |r, c| tip.map[(r, comps[c])]);
            upper[e]
                .view_mut((w0, k), (k, a))
                .copy_from(&(-l.transpose()));
        }
        // the points' rows: z_c − M_c s_e − V_c,e δθ_e = 0, A_z z_c + A_λ δλ_c = c
        for &(i, at) in &layout.points[e] {
            let pt = &points[i];
            let (rows, m) = (pt.twist.nrows(), pt.forces.ncols());
            let mc = DMatrix::from_fn(rows, k, |r, c| pt.twist[(r, comps[c])]);
            a_e.view_mut((at, at), (rows, rows)).fill_with_identity();
            a_e.view_mut((at, s0), (rows, k)).copy_from(&(-mc));
            a_e.view_mut((at, 0), (rows, dofs)).copy_from(&(-&pt.local));
            a_e.view_mut((at + rows, at), (m, rows))
                .copy_from(&pt.row_z);
            a_e.view_mut((at + rows, at + rows), (m, m))
                .copy_from(&pt.row_force);
            rhs[e].rows_mut(at + rows, m).copy_from(&pt.rhs);
        }
    }
    // after the last element: s_n's recurrence and the tip's rows L s_n + C δF = −e
    let last = &mut diag[elements];
    last.view_mut((0, 0), (k, k)).fill_with_identity();
    let l = DMatrix::from_fn(a, k, |r, c| tip.map[(r, comps[c])]);
    last.view_mut((k, 0), (a, k)).copy_from(&l);
    last.view_mut((k, k), (a, a))
        .copy_from(&DMatrix::from_diagonal(&tip.spring));
    rhs[elements].rows_mut(k, a).copy_from(&(-&tip.residual));
    let lu = BlockLu::factor(diag, &upper, &lower).map_err(|p| SingularMatrix::Block(p.0))?;
    let x = lu.solve(rhs).map_err(|p| SingularMatrix::Block(p.0))?;
    let mut dq = DVector::zeros(tangent.size);
    for (e, xe) in x.iter().take(elements).enumerate() {
        dq.rows_mut(e * dofs, dofs).copy_from(&xe.rows(0, dofs));
    }
    let mut forces = vec![DVector::zeros(0); points.len()];
    for (e, list) in layout.points.iter().enumerate() {
        for &(i, at) in list {
            let rows = points[i].twist.nrows();
            forces[i] = x[e].rows(at + rows, points[i].forces.ncols()).into_owned();
        }
    }
    Ok(PointStep {
        dq,
        forces,
        reaction: x[elements].rows(k, a).into_owned(),
    })
}

/// A force f at a point: (q, M_c, V_c,q, f).
pub(crate) type PointForce<'a> = (
    usize,
    &'a DMatrix<f64>,
    &'a DMatrix<f64>,
    nalgebra::Vector3<f64>,
);

/// Σ_c V_cᵀ f_c (the joint torques of forces f_c at points given by their element, twist
/// map M_c and own columns V_c,q, rows 0–2 of each), in O(N + points) by the suffix wrench.
pub(crate) fn point_torques(kin: &Kinematics, dofs: usize, forces: &[PointForce]) -> DVector<f64> {
    let n = kin.columns.len();
    let elements = n / dofs;
    let mut at = vec![nalgebra::Vector6::zeros(); elements + 1];
    let mut out = DVector::zeros(n);
    for &(q, twist, local, f) in forces {
        let w = twist.rows(0, 3).transpose() * f;
        at[q] += nalgebra::Vector6::from_column_slice(w.as_slice());
        let own = local.rows(0, 3).transpose() * f;
        let mut rows = out.rows_mut(q * dofs, dofs);
        rows += own;
    }
    let mut suffix = nalgebra::Vector6::zeros();
    for e in (0..elements).rev() {
        suffix += at[e + 1];
        for j in e * dofs..(e + 1) * dofs {
            out[j] += kin.columns[j].dot(&suffix);
        }
    }
    out
}
