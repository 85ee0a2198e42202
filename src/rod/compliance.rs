//! Segment compliance \[CZ18 eq. 7\] and the principal-axes decomposition of a spatial
//! compliance matrix \[CZ18 eqs. 3–6; Chen et al. 2015\].
//!
//! A compliance C maps a wrench F = \[m; f\] to a twist deformation X = \[ω; v\] = C F, both
//! about the origin and in the axes of one frame; under a change of frame g it transforms
//! by congruence, C′ = Ad_g C Ad_gᵀ (eq. 2).

use nalgebra::{
    Isometry3, Matrix3, Matrix6, SymmetricEigen, Translation3, UnitQuaternion, Vector3, Vector6,
};
use thiserror::Error;

use super::section::Rod;
use crate::math::{adjoint, so3};

/// The compliance at the distal end of a straight uniform segment of length δ, in the
/// distal end frame (z along the segment) \[CZ18 eq. 7\].
///
/// With `shear`, Timoshenko's δ/(κGA) is added to the two transverse translational
/// compliances (design §3); without it the segment is Euler–Bernoulli.
pub fn segment_compliance(rod: &Rod, delta: f64, shear: bool) -> Matrix6<f64> {
    let (eix, eiy) = (rod.bending_stiffness_x(), rod.bending_stiffness_y());
    let gj = rod.torsional_stiffness();
    let ea = rod.axial_stiffness();
    let s = if shear {
        delta / rod.shear_stiffness()
    } else {
        0.0
    };
    let d2 = delta * delta;
    let mut c = Matrix6::zeros();
    c[(0, 0)] = delta / eix;
    c[(1, 1)] = delta / eiy;
    c[(2, 2)] = delta / gj;
    c[(3, 3)] = d2 * delta / (3.0 * eiy) + s;
    c[(4, 4)] = d2 * delta / (3.0 * eix) + s;
    c[(5, 5)] = delta / ea;
    // ω_y ↔ v_x and ω_x ↔ v_y couplings, δ²/(2EI) (eq. 7).
    c[(1, 3)] = d2 / (2.0 * eiy);
    c[(3, 1)] = d2 / (2.0 * eiy);
    c[(0, 4)] = -d2 / (2.0 * eix);
    c[(4, 0)] = -d2 / (2.0 * eix);
    c
}

/// Why a compliance matrix has no principal-axes decomposition.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DecompositionError {
    /// The matrix is not symmetric to within the given relative asymmetry.
    #[error("compliance matrix is not symmetric (relative asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// max |C − Cᵀ| / max |C|.
        asymmetry: f64,
    },
    /// The rotational block A is singular or indefinite, so no centre of compliance exists.
    #[error(
        "rotational compliance A is not positive definite (smallest eigenvalue {min_eigenvalue:e})"
    )]
    RotationalNotPositive {
        /// The smallest eigenvalue of A.
        min_eigenvalue: f64,
    },
    /// The reduced translational block is indefinite, so C is not PSD.
    #[error(
        "reduced translational compliance is indefinite (smallest eigenvalue {min_eigenvalue:e})"
    )]
    TranslationalIndefinite {
        /// The smallest eigenvalue of the reduced D.
        min_eigenvalue: f64,
    },
}

/// One elastic joint of the decomposition: a unit twist t (in the principal frame) and its
/// compliance c, so that the joint contributes c·t·tᵀ to C (eq. 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipalJoint {
    /// t_i = \[e_i; b_i\] (helical, i = 1..3) or \[0; u_j\] (prismatic, i = 4..6).
    pub twist: Vector6<f64>,
    /// c_i: a_i \[rad/(N·m)\] for the helical joints, λ_j \[m/N\] for the prismatic ones.
    pub compliance: f64,
}

impl PrincipalJoint {
    /// The pitch h_i = e_iᵀ b_i of a helical joint (eq. 6); 0 for a pure rotation.
    pub fn pitch(&self) -> f64 {
        let w: Vector3<f64> = self.twist.fixed_rows::<3>(0).into();
        let v: Vector3<f64> = self.twist.fixed_rows::<3>(3).into();
        w.dot(&v)
    }
    /// The axis position r_i = e_i × b_i of a helical joint (eq. 6), in the principal frame.
    pub fn position(&self) -> Vector3<f64> {
        let w: Vector3<f64> = self.twist.fixed_rows::<3>(0).into();
        let v: Vector3<f64> = self.twist.fixed_rows::<3>(3).into();
        w.cross(&v)
    }
}

/// The principal-axes decomposition C = Σ c_i t_i t_iᵀ of a symmetric PSD compliance
/// (eqs. 3–6): the frame {P} where the rotational block is diagonal and the coupling is
/// symmetric, three helical joints along its axes and three prismatic joints.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipalAxes {
    /// The pose of the reference frame (the one C was given in) relative to {P}:
    /// C_P = Ad_g C Ad_gᵀ with g = `principal_from_reference`.
    pub principal_from_reference: Isometry3<f64>,
    /// The six joints, helical first (about P's x, y, z), then prismatic.
    pub joints: [PrincipalJoint; 6],
}

impl PrincipalAxes {
    /// Decomposes a symmetric PSD 6×6 compliance given about the origin of some frame.
    ///
    /// Steps (eq. 3): (1) rotate by the eigenvectors of A so that A is diagonal; (2) move
    /// the reference point by p with p̂ = −skew(B A⁻¹), which makes B_r = B A⁻¹ + p̂
    /// symmetric; (3) split C = \[I; B_r\] A \[I, B_r\] + \[0; U\] Λ \[0, Uᵀ\] with D_r = D − B_r A B_r
    /// = U Λ Uᵀ (eq. 4). Axes already aligned with the frame are kept as they are.
    pub fn decompose(c: &Matrix6<f64>) -> Result<Self, DecompositionError> {
        let scale = c.amax().max(f64::MIN_POSITIVE);
        let asymmetry = (c - c.transpose()).amax() / scale;
        if asymmetry > 1e-12 {
            return Err(DecompositionError::NotSymmetric { asymmetry });
        }
        let a: Matrix3<f64> = c.fixed_view::<3, 3>(0, 0).into();
        let (rotation, a_diag) = principal_rotation(&a);
        let min_a = a_diag.min();
        if min_a <= 0.0 {
            return Err(DecompositionError::RotationalNotPositive {
                min_eigenvalue: min_a,
            });
        }
        let rot = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                rotation,
            )),
        );
        let c1 = adjoint(&rot) * c * adjoint(&rot).transpose();
        let a1: Matrix3<f64> = c1.fixed_view::<3, 3>(0, 0).into();
        let b1: Matrix3<f64> = c1.fixed_view::<3, 3>(3, 0).into();
        let a1_inv = Matrix3::from_diagonal(&a1.diagonal().map(|x| 1.0 / x));
        let p = -so3::vee(&(b1 * a1_inv));
        let g = Isometry3::from_parts(Translation3::from(p), rot.rotation);
        let cp = adjoint(&g) * c * adjoint(&g).transpose();
        let ap: Matrix3<f64> = cp.fixed_view::<3, 3>(0, 0).into();
        let bp: Matrix3<f64> = cp.fixed_view::<3, 3>(3, 0).into();
        let dp: Matrix3<f64> = cp.fixed_view::<3, 3>(3, 3).into();
        let br = bp * a1_inv;
        let br = (br + br.transpose()) * 0.5;
        let dr = dp - br * ap * br;
        let dr = (dr + dr.transpose()) * 0.5;
        let (u, lambda) = principal_rotation(&dr);
        let min_d = lambda.min();
        if min_d < -1e-12 * scale {
            return Err(DecompositionError::TranslationalIndefinite {
                min_eigenvalue: min_d,
            });
        }
        let mut joints = [PrincipalJoint {
            twist: Vector6::zeros(),
            compliance: 0.0,
        }; 6];
        for i in 0..3 {
            let e = Vector3::ith(i, 1.0);
            let b: Vector3<f64> = br.column(i).into();
            joints[i] = PrincipalJoint {
                twist: crate::math::se3::stack(&e, &b),
                compliance: ap[(i, i)],
            };
            // rows of `u` are the eigenvectors of D_r
            let uj: Vector3<f64> = u.row(i).transpose();
            joints[i + 3] = PrincipalJoint {
                twist: crate::math::se3::stack(&Vector3::zeros(), &uj),
                compliance: lambda[i].max(0.0),
            };
        }
        Ok(Self {
            principal_from_reference: g,
            joints,
        })
    }

    /// Σ c_i t_i t_iᵀ, the compliance in the principal frame (eq. 4).
    pub fn principal_compliance(&self) -> Matrix6<f64> {
        self.joints
            .iter()
            .map(|j| j.twist * j.twist.transpose() * j.compliance)
            .sum()
    }

    /// The compliance mapped back to the reference frame: Ad_g⁻¹ C_P Ad_g⁻ᵀ.
    pub fn reference_compliance(&self) -> Matrix6<f64> {
        let h = adjoint(&self.principal_from_reference.inverse());
        h * self.principal_compliance() * h.transpose()
    }
}

/// A proper rotation Q (rows = eigenvectors) with Q S Qᵀ diagonal, and that diagonal.
/// A matrix that is already diagonal (off-diagonals ≤ 1e-14 of its largest entry) keeps Q = I.
fn principal_rotation(s: &Matrix3<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    let off = s[(0, 1)].abs().max(s[(0, 2)].abs()).max(s[(1, 2)].abs());
    if off <= 1e-14 * s.amax() {
        return (Matrix3::identity(), s.diagonal());
    }
    let eig = SymmetricEigen::new(*s);
    let mut q = eig.eigenvectors.transpose();
    if q.determinant() < 0.0 {
        q.row_mut(2).neg_mut();
    }
    (q, eig.eigenvalues)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::section::{Material, Section};
    use nalgebra::{Matrix6, Rotation3};

    fn rod(section: Section) -> Rod {
        Rod {
            length: 1.0,
            section,
            material: Material {
                youngs_modulus: 56e9,
                shear_modulus: 21.5e9,
                density: 0.0,
            },
        }
    }

    fn rel(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
        (a - b).amax() / b.amax()
    }

    /// Mapping the decomposed joints back reproduces eq. (7) at the segment's end, to rounding
    /// (entries span δ/EA ~ 1e-7 to δ³/3EI ~ 1e-6 relative to the largest: 1e-12 is ~1e4 ε).
    #[test]
    fn decomposed_segment_reproduces_eq_7_at_its_end() {
        for section in [
            Section::circle(1e-3),
            Section::general(3e-6, 1.1e-12, 0.8e-12, 1.5e-12),
        ] {
            for shear in [false, true] {
                let r = rod(section);
                let delta = 0.02;
                let c = segment_compliance(&r, delta, shear);
                let p = PrincipalAxes::decompose(&c).expect("PSD");
                let err = rel(&p.reference_compliance(), &c);
                assert!(err < 1e-12, "shear {shear}: reconstruction error {err:e}");
            }
        }
    }

    /// The principal frame of a uniform segment is its mid-point, axes unrotated; there the
    /// compliance is diagonal: δ/EI_xx, δ/EI_yy, δ/GJ and δ³/12EI_yy (x), δ³/12EI_xx (y), δ/EA (z),
    /// plus δ/κGA on x and y with shear — not the δ³/3EI of the paper's eqs. (8)–(9).
    #[test]
    fn principal_frame_is_the_mid_point_with_twelfth_compliances() {
        let r = rod(Section::general(3e-6, 1.1e-12, 0.8e-12, 1.5e-12));
        let delta = 0.02;
        for shear in [false, true] {
            let p = PrincipalAxes::decompose(&segment_compliance(&r, delta, shear)).expect("PSD");
            let g = p.principal_from_reference;
            assert!(
                (g.translation.vector - Vector3::new(0.0, 0.0, delta / 2.0)).norm() < 1e-15,
                "{g:?}"
            );
            assert!(g.rotation.angle() < 1e-12, "rotated principal frame {g:?}");
            let s = if shear {
                delta / r.shear_stiffness()
            } else {
                0.0
            };
            let (eix, eiy) = (r.bending_stiffness_x(), r.bending_stiffness_y());
            let want = [
                delta / eix,
                delta / eiy,
                delta / r.torsional_stiffness(),
                delta.powi(3) / (12.0 * eiy) + s,
                delta.powi(3) / (12.0 * eix) + s,
                delta / r.axial_stiffness(),
            ];
            for (i, j) in p.joints.iter().enumerate() {
                assert!(
                    (j.compliance - want[i]).abs() < 1e-12 * want[i],
                    "joint {i}: {} vs {}",
                    j.compliance,
                    want[i]
                );
                assert!(
                    j.pitch().abs() < 1e-15 && j.position().norm() < 1e-15,
                    "joint {i} is not a pure rotation/translation"
                );
            }
            // the prismatic joints run along x, y, z
            for (i, j) in p.joints[3..].iter().enumerate() {
                let u: Vector3<f64> = j.twist.fixed_rows::<3>(3).into();
                assert!(
                    (u.abs() - Vector3::ith(i, 1.0)).norm() < 1e-12,
                    "prismatic joint {i} along {u:?}"
                );
            }
        }
    }

    /// A general SPD compliance, given in a rotated and displaced frame: the decomposition
    /// rebuilds it, and in {P} the rotational block is diagonal and the coupling symmetric
    /// (the defining properties of eq. (3)).
    #[test]
    fn general_compliance_decomposes_into_diagonal_a_and_symmetric_coupling() {
        // a measured-looking compliance: SPD with every coupling present (M Mᵀ + 0.1 I)
        let m = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let base = m * m.transpose() + Matrix6::identity() * 0.1;
        let g = Isometry3::from_parts(
            Translation3::new(0.01, -0.02, 0.03),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_scaled_axis(Vector3::new(
                0.3, -0.2, 0.5,
            ))),
        );
        let c = adjoint(&g) * base * adjoint(&g).transpose();
        let p = PrincipalAxes::decompose(&c).expect("PSD");
        assert!(rel(&p.reference_compliance(), &c) < 1e-11, "reconstruction");
        let cp = adjoint(&p.principal_from_reference)
            * c
            * adjoint(&p.principal_from_reference).transpose();
        let a: Matrix3<f64> = cp.fixed_view::<3, 3>(0, 0).into();
        let off = a[(0, 1)].abs().max(a[(0, 2)].abs()).max(a[(1, 2)].abs());
        assert!(off < 1e-10 * a.amax(), "A not diagonal in P: {a:e}");
        let b: Matrix3<f64> = cp.fixed_view::<3, 3>(3, 0).into();
        let br = b * Matrix3::from_diagonal(&a.diagonal().map(|x| 1.0 / x));
        assert!(
            br.amax() > 1e-3,
            "the test case has no coupling to symmetrise"
        );
        assert!(
            (br - br.transpose()).amax() < 1e-10 * br.amax(),
            "B A⁻¹ not symmetric: {br:e}"
        );
    }

    #[test]
    fn asymmetric_or_indefinite_compliance_is_refused() {
        let mut c = segment_compliance(&rod(Section::circle(1e-3)), 0.02, false);
        c[(0, 4)] *= 2.0;
        assert!(matches!(
            PrincipalAxes::decompose(&c),
            Err(DecompositionError::NotSymmetric { .. })
        ));
        let mut c = segment_compliance(&rod(Section::circle(1e-3)), 0.02, false);
        c[(0, 0)] = -1.0;
        assert!(matches!(
            PrincipalAxes::decompose(&c),
            Err(DecompositionError::RotationalNotPositive { .. })
        ));
    }
}
