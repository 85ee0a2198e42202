//! The energy Hessian and gradient in body coordinates, block tridiagonal
//! (`docs/solver.md` §2).
//!
//! Body e is the part of the chain after joint e, with orientation R_e and strains ε_e; its
//! coordinates are a right rotation ψ_e (R_e → R_e exp(ψ̂_e)) and ε_e, in the same layout
//! as element e's joint coordinates (one angle about y for a planar model). Every position
//! of the chain is a sum of body vectors, p = ½δ e_z + Σ_e R_e b_e with the arm
//! b_e = ½δ e_z + δ ε_e + ½δ e_z (the last body has only the first half), and element i's
//! weight sits at c_i = ½δ e_z + Σ_{e<i} R_e b_e. So the potential of a dead tip force f and of
//! the weights is V = −Σ_e F_eᵀ R_e b_e + const with F_e = f + Σ_{i>e} m_i g, one term per
//! body, and the elastic energy Σ ½ φ_eᵀKφ_e couples neighbours only (`joint`).
//!
//! One body's load term, with F̃ = R_eᵀF_e (`docs/solver.md` §2.3):
//! ∂V/∂ψ = F̃ × b, ∂²V/∂ψ² = (F̃·b) I − ½(F̃bᵀ + bF̃ᵀ), ∂²V/∂ψ∂ε_c = δ F̃ × e_c, ∂V/∂ε = −δ F̃.

use nalgebra::{DVector, Matrix3, Matrix6, SMatrix, Vector3};

use super::super::block_tridiagonal::BlockTridiagonal;
use super::super::loads::LoadState;
use super::joint::{spherical, JointTerms};
use crate::math::so3;
use crate::rod::chain::Kinematics;
use crate::rod::{Chain, ElementModel};

/// Which of the six body coordinates \[ψ_x, ψ_y, ψ_z, ε_x, ε_y, ε_z\] a model has, in the
/// order of its joint coordinates.
pub(crate) fn body_coordinates(model: ElementModel) -> &'static [usize] {
    match model {
        ElementModel::Planar => &[1],
        ElementModel::PlanarExtensible => &[1, 5],
        ElementModel::Thin => &[0, 1, 2],
        ElementModel::ThinExtensible => &[0, 1, 2, 5],
        ElementModel::Full => &[0, 1, 2, 3, 4, 5],
    }
}

/// One element's values spread into the six-layout.
pub(crate) fn spread(model: ElementModel, values: &[f64]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (i, &c) in body_coordinates(model).iter().enumerate() {
        out[c] = values[i];
    }
    out
}

/// R_e, body e's orientation in B.
pub(crate) fn body_rotation(kin: &Kinematics, e: usize) -> Matrix3<f64> {
    match kin.joint_frames.get(e + 1) {
        Some(next) => next.rotation,
        None => kin.tip.rotation,
    }
}

/// b_e, body e's arm in its own frame: δ ε_e plus ½δ e_z, plus another ½δ e_z unless it is
/// the last body.
pub(crate) fn arm(chain: &Chain, strain: &Vector3<f64>, e: usize) -> Vector3<f64> {
    let delta = chain.segment_length();
    let halves = if e + 1 < chain.segments { 1.0 } else { 0.5 };
    strain * delta + Vector3::new(0.0, 0.0, halves * delta)
}

/// The elastic terms of joint e (a revolute joint about y has only the yy entries).
fn joint_terms(model: ElementModel, values: &[f64; 6], k: &[f64; 6]) -> JointTerms {
    let phi = Vector3::new(values[0], values[1], values[2]);
    if model.is_planar() {
        let ky = k[1];
        let y = |v: f64| Matrix3::from_diagonal(&Vector3::new(0.0, v, 0.0));
        JointTerms {
            gradient_a: Vector3::new(0.0, -ky * phi.y, 0.0),
            gradient_b: Vector3::new(0.0, ky * phi.y, 0.0),
            aa: y(ky),
            ab: y(-ky),
            bb: y(ky),
        }
    } else {
        spherical(&phi, &Vector3::new(k[0], k[1], k[2]))
    }
}

/// The load and strain part of body e's diagonal block in the six-layout.
fn body_block(
    chain: &Chain,
    kin: &Kinematics,
    loads: &LoadState,
    values: &[f64; 6],
    k: &[f64; 6],
    e: usize,
) -> Matrix6<f64> {
    let strain = Vector3::new(values[3], values[4], values[5]);
    let b = arm(chain, &strain, e);
    let force: Vector3<f64> = loads.joint_wrench(e).fixed_rows::<3>(3).into();
    let ft = body_rotation(kin, e).transpose() * force;
    let mut m = Matrix6::zeros();
    let rr = Matrix3::identity() * ft.dot(&b) - (ft * b.transpose() + b * ft.transpose()) * 0.5;
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rr);
    let rs = so3::hat(&ft) * chain.segment_length();
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&rs);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&rs.transpose());
    for c in 0..3 {
        m[(3 + c, 3 + c)] = k[3 + c];
    }
    m
}

/// Picks a model's rows and columns out of a six-layout block.
fn pick<const D: usize>(model: ElementModel, m: &Matrix6<f64>) -> SMatrix<f64, D, D> {
    let c = body_coordinates(model);
    SMatrix::from_fn(|i, j| m[(c[i], c[j])])
}

fn embed(m: &Matrix3<f64>) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(m);
    out
}

/// Element e's coordinates and stiffnesses in the six-layout.
fn element(chain: &Chain, q: &DVector<f64>, stiffness: &DVector<f64>, e: usize) -> Layout {
    let d = chain.model.dofs();
    let range = e * d..(e + 1) * d;
    Layout {
        values: spread(chain.model, &q.as_slice()[range.clone()]),
        stiffness: spread(chain.model, &stiffness.as_slice()[range]),
    }
}

struct Layout {
    values: [f64; 6],
    stiffness: [f64; 6],
}

/// Assembles the energy Hessian H_ψ at q into `out` (D = the model's coordinates per
/// element). The loads are those of `loads` that derive from a potential: its force parts
/// (dead tip force, a held tip's reaction force, weight); couples enter only the gradient.
pub(crate) fn assemble_hessian<const D: usize>(
    chain: &Chain,
    kin: &Kinematics,
    stiffness: &DVector<f64>,
    loads: &LoadState,
    q: &DVector<f64>,
    out: &mut BlockTridiagonal<D>,
) {
    if chain.model.is_planar() {
        return assemble_planar::<D>(chain, kin, stiffness, loads, q, out);
    }
    let n = chain.segments;
    out.clear(n);
    let model = chain.model;
    let mut current = element(chain, q, stiffness, 0);
    let mut joint = joint_terms(model, &current.values, &current.stiffness);
    for e in 0..n {
        let mut block = body_block(chain, kin, loads, &current.values, &current.stiffness, e);
        block += embed(&joint.bb);
        if e > 0 {
            out.lower[e] = pick::<D>(model, &embed(&joint.ab.transpose()));
        }
        if e + 1 < n {
            let next = element(chain, q, stiffness, e + 1);
            let next_joint = joint_terms(model, &next.values, &next.stiffness);
            block += embed(&next_joint.aa);
            current = next;
            joint = next_joint;
        }
        out.diagonal[e] = pick::<D>(model, &block);
    }
}

/// [`assemble_hessian`] for a planar chain (one angle about y per body, and its axial
/// strain): the formulas above with every rotation about y, F̃ = (F̃_x, 0, F̃_z) and the arm
/// b = (0, 0, b_z): H_ψψ = k_e + k_{e+1} + F̃_z b_z, H_ψε = −δ F̃_x, H_εε = k_ε, and −k_e
/// between neighbours.
fn assemble_planar<const D: usize>(
    chain: &Chain,
    kin: &Kinematics,
    stiffness: &DVector<f64>,
    loads: &LoadState,
    q: &DVector<f64>,
    out: &mut BlockTridiagonal<D>,
) {
    let n = chain.segments;
    out.clear(n);
    let delta = chain.segment_length();
    for e in 0..n {
        let k = stiffness[e * D];
        let k_next = if e + 1 < n {
            stiffness[(e + 1) * D]
        } else {
            0.0
        };
        let strain = if D == 2 { q[e * D + 1] } else { 0.0 };
        let halves = if e + 1 < n { 1.0 } else { 0.5 };
        let arm = halves * delta + delta * strain;
        let force: Vector3<f64> = loads.joint_wrench(e).fixed_rows::<3>(3).into();
        let ft = body_rotation(kin, e).transpose() * force;
        let block = &mut out.diagonal[e];
        block[(0, 0)] = k + k_next + ft.z * arm;
        if D == 2 {
            block[(0, 1)] = -delta * ft.x;
            block[(1, 0)] = -delta * ft.x;
            block[(1, 1)] = stiffness[e * D + 1];
        }
        if e > 0 {
            out.lower[e][(0, 0)] = -k;
        }
    }
}

/// g_ψ = Tᵀ τ, the energy gradient in body coordinates from the joint-coordinate one:
/// δφ_e = J_r⁻¹(φ_e) ψ_e − J_l⁻¹(φ_e) ψ_{e−1} (planar: δθ_e = ψ_e − ψ_{e−1}), so
/// g_e = J_r⁻ᵀ(φ_e) τ_e − J_l⁻ᵀ(φ_{e+1}) τ_{e+1} on the rotation and g_e = τ_e on the strains.
pub(crate) fn body_gradient(
    model: ElementModel,
    q: &DVector<f64>,
    tau: &DVector<f64>,
    out: &mut DVector<f64>,
) {
    let d = model.dofs();
    let n = q.len() / d;
    out.copy_from(tau);
    if model.is_planar() {
        for e in 0..n.saturating_sub(1) {
            out[e * d] -= tau[(e + 1) * d];
        }
        return;
    }
    let phi = |e: usize| Vector3::new(q[e * d], q[e * d + 1], q[e * d + 2]);
    let torque = |e: usize| Vector3::new(tau[e * d], tau[e * d + 1], tau[e * d + 2]);
    for e in 0..n {
        let mut g = so3::left_jacobian_inv(&-phi(e)).transpose() * torque(e);
        if e + 1 < n {
            g -= so3::left_jacobian_inv(&phi(e + 1)).transpose() * torque(e + 1);
        }
        out.fixed_rows_mut::<3>(e * d).copy_from(&g);
    }
}

/// The tip constraint Jacobian in body coordinates, per body: rows 0–2 the tip's rotation
/// in its own frame (the last body's ψ alone), rows 3–5 the tip position in B:
/// ∂p/∂ψ_e = −R_e b̂_e, ∂p/∂ε_e = δ R_e.
pub(crate) fn tip_jacobian<const D: usize>(
    chain: &Chain,
    kin: &Kinematics,
    q: &DVector<f64>,
    out: &mut Vec<SMatrix<f64, 6, D>>,
) {
    let n = chain.segments;
    let model = chain.model;
    let coords = body_coordinates(model);
    out.clear();
    for e in 0..n {
        let values = spread(model, &q.as_slice()[e * D..(e + 1) * D]);
        let strain = Vector3::new(values[3], values[4], values[5]);
        let r = body_rotation(kin, e);
        let mut full = SMatrix::<f64, 6, 6>::zeros();
        if e + 1 == n {
            full.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&Matrix3::identity());
        }
        let turn = -(r * so3::hat(&arm(chain, &strain, e)));
        full.fixed_view_mut::<3, 3>(3, 0).copy_from(&turn);
        full.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(r * chain.segment_length()));
        out.push(SMatrix::from_fn(|i, j| full[(i, coords[j])]));
    }
}

/// Adds a 3×3 block on the rotation coordinates ψ to a body's D×D block.
pub(crate) fn add_rotation_block<const D: usize>(
    model: ElementModel,
    block: &mut SMatrix<f64, D, D>,
    m: &Matrix3<f64>,
) {
    let coords = body_coordinates(model);
    for (i, &ci) in coords.iter().enumerate() {
        for (j, &cj) in coords.iter().enumerate() {
            if ci < 3 && cj < 3 {
                block[(i, j)] += m[(ci, cj)];
            }
        }
    }
}
