//! Stresses in a cross-section from the wrench it carries, at the section's recovery points.
//!
//! With the section's wrench `force = [V_x, V_y, N]`, `moment = [M_x, M_y, T]` (the wrench
//! the material beyond the section applies to the material before it, in the section's
//! principal frame; `solve::sections`), at the point (x, y):
//!
//! ```text
//! σ = N/A + M_x y/I_xx − M_y x/I_yy          (Euler–Bernoulli; tension positive)
//! τ = T t(x, y) + V_x a(x, y) + V_y b(x, y)   (shear per unit load: rod::shape)
//! σ_vM = √(σ² + 3|τ|²)                       (von Mises for a beam's σ_zz, τ_xz, τ_yz)
//! ```
//!
//! The signs: a positive M_x turns the section about +x, which stretches the fibres at
//! +y (κ_x > 0 bends the rod towards −y: d₃′ = κ × d₃); a positive M_y stretches those at −x.
//! The shear from a shear force is Jourawski's chord average taken in the force's direction
//! (an engineering estimate, exact on the neutral axis of a rectangle), the torsion shear
//! exact for circles, tubes and ellipses and Saint-Venant's series for a rectangle.

use nalgebra::Vector2;

use super::section::Section;
use super::shape::{RecoveryPoint, SectionShape};

/// A section shape ready for stresses: its properties and recovery points, and an optional
/// allowable stress.
#[derive(Clone, Debug, PartialEq)]
pub struct StressModel {
    /// The shape.
    pub shape: SectionShape,
    /// Its properties (A, I_xx, I_yy, J).
    pub section: Section,
    /// The fixed recovery points.
    pub points: Vec<RecoveryPoint>,
    /// σ_allow \[Pa\]: utilisation is σ_vM / σ_allow.
    pub allowable_stress: Option<f64>,
}

/// The stress at one point of a section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointStress {
    /// (x, y) \[m\], in the section's principal axes.
    pub position: Vector2<f64>,
    /// σ \[Pa\], the normal stress (tension positive).
    pub normal: f64,
    /// (τ_xz, τ_yz) \[Pa\].
    pub shear: Vector2<f64>,
    /// σ_vM \[Pa\].
    pub von_mises: f64,
}

/// The largest von Mises stress over a rod: where, and how far from the allowable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressPeak {
    /// The index of the section (in `Solution::sections`).
    pub section: usize,
    /// s \[m\], its arc length.
    pub arc_length: f64,
    /// The stress at the point of the largest σ_vM.
    pub stress: PointStress,
    /// σ_vM / σ_allow, when an allowable stress is given.
    pub utilisation: Option<f64>,
}

impl StressModel {
    /// The model of `shape` (its dimensions checked by [`SectionShape::check`]).
    pub fn new(shape: SectionShape, allowable_stress: Option<f64>) -> Self {
        Self {
            section: shape.section(),
            points: shape.recovery_points(),
            shape,
            allowable_stress,
        }
    }

    /// The stress at `point` under the section wrench (force, moment), section frame.
    pub fn stress_at(
        &self,
        point: &RecoveryPoint,
        force: &nalgebra::Vector3<f64>,
        moment: &nalgebra::Vector3<f64>,
    ) -> PointStress {
        let s = &self.section;
        let (x, y) = (point.position.x, point.position.y);
        let normal = force.z / s.area + moment.x * y / s.ixx - moment.y * x / s.iyy;
        let shear = point.torsion * moment.z + point.shear_x * force.x + point.shear_y * force.y;
        PointStress {
            position: point.position,
            normal,
            shear,
            von_mises: (normal * normal + 3.0 * shear.norm_squared()).sqrt(),
        }
    }

    /// The point of a section of the largest von Mises stress: over the fixed recovery
    /// points and, on a round boundary x = a cos t, y = b sin t, the two points where the
    /// bending stress M_x y/I_xx − M_y x/I_yy is extreme, (cos t, sin t) ∝ ±(−a M_y/I_yy,
    /// b M_x/I_xx).
    pub fn section_peak(
        &self,
        force: &nalgebra::Vector3<f64>,
        moment: &nalgebra::Vector3<f64>,
    ) -> PointStress {
        let mut best = PointStress {
            position: Vector2::zeros(),
            normal: 0.0,
            shear: Vector2::zeros(),
            von_mises: f64::NEG_INFINITY,
        };
        let mut consider = |p: &RecoveryPoint| {
            let st = self.stress_at(p, force, moment);
            if st.von_mises > best.von_mises {
                best = st;
            }
        };
        for p in &self.points {
            consider(p);
        }
        if let Some((a, b)) = self.shape.round_boundary() {
            let s = &self.section;
            let d = Vector2::new(-a * moment.y / s.iyy, b * moment.x / s.ixx);
            if let Some(d) = d.try_normalize(f64::MIN_POSITIVE) {
                for sign in [1.0, -1.0] {
                    let p = self.shape.recovery_point(sign * a * d.x, sign * b * d.y);
                    consider(&p);
                }
            }
        }
        best
    }

    /// σ_vM / σ_allow of a stress, when an allowable stress is given.
    pub fn utilisation(&self, von_mises: f64) -> Option<f64> {
        self.allowable_stress.map(|a| von_mises / a)
    }
}
