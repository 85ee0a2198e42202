//! The implicit/explicit split of a rod's tangent stiffness for the engine coupling.
//!
//! rapier's joint motors are diagonal: a generic joint holds independent springs about and
//! along the three axes of its frame, with no coupling between rotation and translation. A
//! rod's tip stiffness K (6×6, twist \[ω; v\] → wrench \[m; f\]) couples them strongly at the
//! tip (a cantilever's normalised coupling is √3/2), so the block-diagonal part alone,
//! anchored at the tip, leaves the payload free to turn with its holder while its position
//! lags: the spring model then drives the bodies into states the rod cannot reach.
//!
//! Two steps make the motor springs a faithful and unconditionally stable model:
//!
//! 1. **The elastic centre.** Moving the reference point by r (twist at the tip = A·twist
//!    at c, A = \[\[I, 0\], \[r̂, I\]\], c = tip + r) gives K_c = AᵀKA, whose translational block
//!    is unchanged and whose coupling block is B(r) = K_rt − r̂ K_tt, linear in r. The point c
//!    minimising the normalised coupling ‖K_rr^{-½} B(r) K_tt^{-½}‖_F (a 9×3 linear least
//!    squares problem) is the rod's elastic centre: for a straight cantilever it is the
//!    mid-point, where the coupling vanishes (the centre of compliance of the principal-axes
//!    decomposition).
//! 2. **Inflation.** What coupling remains, σ = ‖K_rr^{-½} B K_tt^{-½}‖₂ at c, is covered by
//!    carrying D = (1 + σ)·blockdiag(K_rr, K_tt) implicitly. Then E = D − K is positive
//!    semidefinite (\[\[σK_rr, −B\], \[−Bᵀ, σK_tt\]\] ⪰ 0 exactly when σ² ≥ ‖K_rr^{-½}BK_tt^{-½}‖₂²),
//!    and the engine step, which applies the rod's wrench W(g_n) explicitly and −D(g − g_n)
//!    implicitly, is linearly M(x⁺ − 2x + x⁻)/h² + K x⁺ + E(x⁺ − x) = 0: multiplied by
//!    (x⁺ − x) it shows that ½|v|²_M + ½|x|²_K never grows, for any time step and mass.
//!    At an equilibrium the springs are at rest, so the static result is the rod's own.
//!
//! Everything here is nalgebra f64: it knows nothing of rapier.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, SVD};

use crate::math::so3::hat;

/// The implicit springs of a rod between two bodies, at one anchor point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitStiffness {
    /// The anchor c (W) \[m\].
    pub anchor: Vector3<f64>,
    /// Axes (columns, W, right-handed) and stiffnesses \[N·m/rad\] of the rotational springs.
    pub angular_axes: Matrix3<f64>,
    /// Rotational stiffness about each axis; 0 = free.
    pub angular: [f64; 3],
    /// Axes (columns, W, right-handed) of the translational springs.
    pub linear_axes: Matrix3<f64>,
    /// Translational stiffness along each axis \[N/m\]; 0 = free.
    pub linear: [f64; 3],
    /// The normalised coupling left at the anchor (0 = K is block diagonal there).
    pub coupling: f64,
}

/// Where the anchor goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Anchor {
    /// The elastic centre, at most `reach` from the tip.
    ElasticCentre {
        /// The largest distance from the tip \[m\] (the rod's length).
        reach: f64,
    },
    /// A given point (W).
    At(Vector3<f64>),
}

/// M^{-½} for a symmetric PSD M, with directions of (near-)zero stiffness mapped to zero.
fn inverse_sqrt(m: &Matrix3<f64>) -> Matrix3<f64> {
    let eig = SymmetricEigen::new((m + m.transpose()) * 0.5);
    let max = eig.eigenvalues.amax();
    let mut d = Matrix3::zeros();
    for i in 0..3 {
        let v = eig.eigenvalues[i];
        if v > 1e-12 * max && v.is_finite() {
            d[(i, i)] = 1.0 / v.sqrt();
        }
    }
    eig.eigenvectors * d * eig.eigenvectors.transpose()
}

/// Axes and positive stiffnesses of a symmetric 3×3 block; eigenvalues at or below 1e-9 of
/// the largest (or negative) give no spring.
fn axes_of(m: &Matrix3<f64>) -> (Matrix3<f64>, [f64; 3]) {
    let eig = SymmetricEigen::new((m + m.transpose()) * 0.5);
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let max = eig.eigenvalues.max();
    let mut k = [0.0; 3];
    for (i, s) in k.iter_mut().enumerate() {
        let v = eig.eigenvalues[i];
        *s = if v.is_finite() && v > 1e-9 * max {
            v
        } else {
            0.0
        };
    }
    (axes, k)
}

/// The spectral norm of K_rr^{-½} B K_tt^{-½}.
fn normalised_coupling(k: &Matrix6<f64>) -> f64 {
    let rr: Matrix3<f64> = k.fixed_view::<3, 3>(0, 0).into();
    let rt: Matrix3<f64> = k.fixed_view::<3, 3>(0, 3).into();
    let tt: Matrix3<f64> = k.fixed_view::<3, 3>(3, 3).into();
    let n = inverse_sqrt(&rr) * rt * inverse_sqrt(&tt);
    n.singular_values().max()
}

/// K moved to the point tip + r: AᵀKA with A = \[\[I, 0\], \[r̂, I\]\].
pub(crate) fn moved(k: &Matrix6<f64>, r: &Vector3<f64>) -> Matrix6<f64> {
    let mut a = Matrix6::identity();
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&hat(r));
    a.transpose() * k * a
}

/// The offset r of the elastic centre from the tip: the least-squares solution of
/// K_rr^{-½}(K_rt − r̂ K_tt)K_tt^{-½} = 0 (minimum norm where K leaves it free, e.g. a pin's
/// free rotations).
fn elastic_centre_offset(k: &Matrix6<f64>) -> Vector3<f64> {
    let rr: Matrix3<f64> = k.fixed_view::<3, 3>(0, 0).into();
    let rt: Matrix3<f64> = k.fixed_view::<3, 3>(0, 3).into();
    let tt: Matrix3<f64> = k.fixed_view::<3, 3>(3, 3).into();
    let (wr, wt) = (inverse_sqrt(&rr), inverse_sqrt(&tt));
    let target = wr * rt * wt;
    let mut g = nalgebra::SMatrix::<f64, 9, 3>::zeros();
    for axis in 0..3 {
        let column = wr * hat(&Vector3::ith(axis, 1.0)) * tt * wt;
        g.column_mut(axis).copy_from_slice(column.as_slice());
    }
    let rhs = nalgebra::SVector::<f64, 9>::from_column_slice(target.as_slice());
    let svd = SVD::new(g, true, true);
    let eps = 1e-9 * svd.singular_values.max();
    svd.solve(&rhs, eps)
        .map(|r| r.into_owned())
        .unwrap_or_else(|_| Vector3::zeros())
}

/// Splits the tip stiffness `k` (W axes, reference point `tip`) into the springs that the
/// engine carries implicitly (see the module docs), inflated by 1 + σ when `inflate`.
/// `None` when K is not finite.
pub fn split(
    k: &Matrix6<f64>,
    tip: &Vector3<f64>,
    anchor: Anchor,
    inflate: bool,
) -> Option<SplitStiffness> {
    if !k.iter().all(|v| v.is_finite()) {
        return None;
    }
    let sym = (k + k.transpose()) * 0.5;
    let r = match anchor {
        Anchor::At(point) => point - tip,
        Anchor::ElasticCentre { reach } => {
            let r = elastic_centre_offset(&sym);
            let norm = r.norm();
            if norm.is_finite() && norm <= reach {
                r
            } else if norm.is_finite() {
                r * (reach / norm)
            } else {
                Vector3::zeros()
            }
        }
    };
    let kc = moved(&sym, &r);
    let coupling = normalised_coupling(&kc);
    let inflate = match (inflate, coupling.is_finite()) {
        (false, _) => 1.0,
        (true, true) => 1.0 + coupling,
        (true, false) => 2.0,
    };
    let rr: Matrix3<f64> = kc.fixed_view::<3, 3>(0, 0).into();
    let tt: Matrix3<f64> = kc.fixed_view::<3, 3>(3, 3).into();
    let (angular_axes, mut angular) = axes_of(&rr);
    let (linear_axes, mut linear) = axes_of(&tt);
    for s in angular.iter_mut().chain(linear.iter_mut()) {
        *s *= inflate;
    }
    Some(SplitStiffness {
        anchor: tip + r,
        angular_axes,
        angular,
        linear_axes,
        linear,
        coupling,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::{ElementModel, Material, Rod, Section};
    use crate::solve::{solve, Problem, SolveParams, TipCondition};
    use nalgebra::Isometry3;

    fn steel() -> Rod {
        Rod {
            length: 0.1,
            section: Section::circle(2e-3),
            material: Material {
                youngs_modulus: 200e9,
                shear_modulus: 80e9,
                density: 0.0,
            },
        }
    }

    fn clamped_stiffness(tip: Isometry3<f64>) -> (Matrix6<f64>, Vector3<f64>) {
        let params = SolveParams {
            tip_stiffness: true,
            ..SolveParams::default()
        };
        let s = solve(
            &Problem::new(
                steel(),
                ElementModel::ThinExtensible,
                40,
                TipCondition::Pose(tip),
            ),
            &params,
            None,
        )
        .unwrap();
        (s.tip_stiffness.unwrap(), s.tip.translation.vector)
    }

    #[test]
    fn straight_cantilever_elastic_centre_is_the_mid_point() {
        let l = steel().length;
        let (k, tip) = clamped_stiffness(Isometry3::translation(0.0, 0.0, l));
        let s = split(&k, &tip, Anchor::ElasticCentre { reach: l }, true).unwrap();
        assert!(
            (s.anchor - Vector3::new(0.0, 0.0, l / 2.0)).norm() < 1e-3 * l,
            "{:?}",
            s.anchor
        );
        assert!(s.coupling < 1e-3, "{}", s.coupling);
        let at_tip = split(&k, &tip, Anchor::At(tip), true).unwrap();
        assert!(
            (at_tip.coupling - 0.75f64.sqrt()).abs() < 1e-2,
            "{}",
            at_tip.coupling
        );
    }
}
