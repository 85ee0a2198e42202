//! The checks of single fields that several parts of the case format share: a rotation
//! matrix, a 3-vector, a positive number, each error naming its field.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::error::CaseError;
use super::input::{Rows3, Vec3};

/// How far a given rotation may be from orthonormal with det +1: ‖RᵀR − I‖_F and |det R − 1|.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// A rotation from its row-major rows, checked to be orthonormal with det +1 within
/// [`ROTATION_TOLERANCE`], then projected onto SO(3) (R = UVᵀ of its SVD) so that the
/// solver sees an exact rotation.
pub(crate) fn rotation(field: &str, rows: &Rows3) -> Result<UnitQuaternion<f64>, CaseError> {
    let m = Matrix3::from_fn(|i, j| rows[i][j]);
    let expected = "must be a rotation matrix: 3 rows of 3 numbers, row-major, whose columns are the frame's axes in W (orthonormal, determinant +1";
    if !m.iter().all(|x| x.is_finite()) {
        return Err(CaseError::invalid(
            field,
            format!("{expected}); it has a non-finite entry"),
        ));
    }
    let orthonormality = (m.transpose() * m - Matrix3::identity()).norm();
    let det = m.determinant();
    if orthonormality > ROTATION_TOLERANCE || (det - 1.0).abs() > ROTATION_TOLERANCE {
        return Err(CaseError::invalid(
            field,
            format!(
                "{expected}, each within {ROTATION_TOLERANCE:e}); got ‖RᵀR − I‖ = {orthonormality:.3e}, det R = {det:.6}"
            ),
        ));
    }
    let svd = m.svd(true, true);
    match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => Ok(UnitQuaternion::from_rotation_matrix(
            &Rotation3::from_matrix_unchecked(u * v_t),
        )),
        _ => Err(CaseError::invalid(
            field,
            format!("{expected}); its singular value decomposition failed"),
        )),
    }
}

pub(crate) fn vector(field: &str, v: &Vec3) -> Result<Vector3<f64>, CaseError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::from(*v))
    } else {
        Err(CaseError::invalid(
            field,
            format!("must be 3 finite numbers, got {v:?}"),
        ))
    }
}

pub(crate) fn positive(field: &str, value: f64, unit: &str) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CaseError::invalid(
            field,
            format!("must be a positive finite number [{unit}], got {value}"),
        ))
    }
}
