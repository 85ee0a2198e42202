//! The boundary of a problem in the base frame B (what holds the tip, the loads, gravity),
//! and the path between two boundaries that a warm start follows.
//!
//! A warm start carries the boundary it was solved under. When the next problem differs
//! (the bodies holding the rod moved, a load changed), the solver follows the equilibria of
//! the boundaries b(λ) between the two, λ from 0 (solved) to 1 (wanted): held targets along
//! the SE(3) geodesic T(λ) = T₀ exp(λ log(T₀⁻¹T₁)), pins along the straight line, loads and
//! gravity linearly. Every point of the path is a physical equilibrium, so the branch the
//! rod is on is kept, as it is when the boundary really moves that way.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::loads::Loads;
use super::system::{Kind, System, Target};
use crate::math::se3::{self, Twist};
use crate::math::Wrench;

/// What a solve was posed under, in B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Boundary {
    pub(crate) kind: Kind,
    pub(crate) loads: Loads,
}

fn isometry(t: &Target) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(t.position),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(t.rotation)),
    )
}

fn target(g: &Isometry3<f64>) -> Target {
    Target {
        rotation: g.rotation.to_rotation_matrix().into_inner(),
        position: g.translation.vector,
        rotation_vector: None,
    }
}

/// T₀ exp(λ log(T₀⁻¹T₁)); between two targets given with their turns, φ(λ) = φ₀ + λ(φ₁ − φ₀)
/// and the tip point along the straight line instead, so that the turns between them count
/// (the geodesic takes the shortest rotation, and forgets whole turns).
fn geodesic(a: &Target, b: &Target, lambda: f64) -> Target {
    if let (Some(pa), Some(pb)) = (a.rotation_vector, b.rotation_vector) {
        let phi = pa + (pb - pa) * lambda;
        return Target {
            rotation: crate::math::so3::exp(&phi).into_inner(),
            position: lerp(&a.position, &b.position, lambda),
            rotation_vector: Some(phi),
        };
    }
    let (ga, gb) = (isometry(a), isometry(b));
    let xi = se3::log(&(ga.inverse() * gb)).as_vector() * lambda;
    target(&(ga * se3::exp(&Twist::from_vector(&xi))))
}

fn lerp(a: &Vector3<f64>, b: &Vector3<f64>, lambda: f64) -> Vector3<f64> {
    a + (b - a) * lambda
}

impl Boundary {
    /// |φ₁ − φ₀| \[rad\] between two held targets given with their turns; zero otherwise.
    pub(crate) fn turn_to(&self, to: &Boundary) -> f64 {
        let phi = |k: &Kind| match k {
            Kind::Pose(t) => t.rotation_vector,
            _ => None,
        };
        match (phi(&self.kind), phi(&to.kind)) {
            (Some(a), Some(b)) => (b - a).norm(),
            _ => 0.0,
        }
    }

    /// The boundary λ of the way from `self` (λ = 0) to `to` (λ = 1); `None` when the two
    /// hold the tip differently (then there is no path between them).
    pub(crate) fn towards(&self, to: &Boundary, lambda: f64) -> Option<Boundary> {
        let kind = match (self.kind, to.kind) {
            (Kind::Load, Kind::Load) => Kind::Load,
            (Kind::Pose(a), Kind::Pose(b)) => Kind::Pose(geodesic(&a, &b, lambda)),
            (Kind::Pin(a), Kind::Pin(b)) => Kind::Pin(lerp(&a, &b, lambda)),
            (
                Kind::Guide { target: a, .. },
                Kind::Guide {
                    target: b,
                    total_length: total,
                },
            ) => Kind::Guide {
                target: geodesic(&a, &b, lambda),
                total_length: total,
            },
            _ => return None,
        };
        let (a, b) = (&self.loads, &to.loads);
        let loads = Loads {
            tip_force: lerp(&a.tip_force, &b.tip_force, lambda),
            tip_couple: lerp(&a.tip_couple, &b.tip_couple, lambda),
            spatial_wrench: a.spatial_wrench + (b.spatial_wrench - a.spatial_wrench) * lambda,
            follower: Wrench::new(
                lerp(&a.follower.moment, &b.follower.moment, lambda),
                lerp(&a.follower.force, &b.follower.force, lambda),
            ),
            gravity: lerp(&a.gravity, &b.gravity, lambda),
            mass_per_length: b.mass_per_length,
        };
        Some(Boundary { kind, loads })
    }
}

impl System {
    /// The boundary this system poses.
    pub(crate) fn boundary(&self) -> Boundary {
        Boundary {
            kind: self.kind,
            loads: self.loads,
        }
    }

    /// The same rod and discretisation under another boundary.
    pub(crate) fn with_boundary(&self, boundary: &Boundary) -> System {
        System {
            kind: boundary.kind,
            loads: boundary.loads,
            ..self.clone()
        }
    }
}
