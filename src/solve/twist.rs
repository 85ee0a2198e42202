//! How far a state is twisted: its total twist, its writhe, and their sum, the linking
//! (`docs/solver.md` §5.5).
//!
//! - **Twist** Tw = Σₑ φₑ·e_z \[rad\]: the torsion component of every element's joint
//!   rotation φₑ (in the element's own frame, so φₑ·e_z is ∫κ_z ds over the element: the
//!   body angular velocity of exp(tφ̂) is φ itself). For a straight rod between coaxial
//!   clamps turned by φ_z it is φ_z exactly, turns and all; a planar chain has none.
//! - **Writhe** 2π·Wr \[rad\]: Gauss's double integral over the centreline closed by two
//!   rays, back from the base along −d₃(0) and on from the tip along d₃(L) (the closure of
//!   an open rod between clamps, Fuller \[F71\]), each pair of the polygon's segments adding
//!   its exact solid angle (Klenin and Langowski \[KL00\], eq. 13):
//!
//!   Ω = sign((r₃₄ × r₁₂)·r₁₃)·Σₖ asin(nₖ·nₖ₊₁), n₁ ∝ r₁₃ × r₁₄, n₂ ∝ r₁₄ × r₂₄,
//!   n₃ ∝ r₂₄ × r₂₃, n₄ ∝ r₂₃ × r₁₃ (rᵢⱼ = pⱼ − pᵢ, segments p₁p₂ and p₃p₄),
//!   Wr = Σ_{i<j} Ω_ij / 2π.
//!
//!   The rays are segments 10⁴·L long (what the far parts add is O(10⁻⁴) of the rod's
//!   lateral excursion over L, in turns). A planar or straight centreline has none.
//! - **Linking** Lk = Tw + 2π·Wr (Călugăreanu–White \[W69\]): unchanged by every smooth
//!   deformation with the clamps held, and changed by ±4π (two turns) when the centreline
//!   passes through itself (a crossing changes Wr by ±2). Self-contact is not modelled, so
//!   the solver can take such a crossing; a target given with its turns, half a turn or
//!   more ([`TipCondition::TurnedPose`](super::TipCondition::TurnedPose)), refuses states
//!   whose linking differs by π or more from the way that reached them (`solve::cold`,
//!   `solve::driver`). For clamps turned about their common axis by φ_z the linking of
//!   every state reached without a crossing is φ_z: a straight rod carries it all as
//!   twist, a buckled one moves part of it into writhe.
//!
//! \[F71\]: F. B. Fuller, "The writhing number of a space curve", PNAS 68 (1971) 815–819.
//! \[KL00\]: K. Klenin, J. Langowski, "Computation of writhe in modeling of supercoiled
//! DNA", Biopolymers 54 (2000) 307–317.
//! \[W69\]: J. H. White, "Self-linking and the Gauss integral in higher dimensions",
//! Am. J. Math. 91 (1969) 693–728.

use nalgebra::Vector3;

use super::report::{Solution, State};
use super::system::System;
use crate::rod::Kinematics;

/// The twist, writhe and linking of one state, all in radians (turns × 2π).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twisting {
    /// Tw = Σₑ φₑ·e_z, the total twist angle \[rad\].
    pub twist: f64,
    /// 2π·Wr, the writhe of the centreline closed by the end rays \[rad\].
    pub writhe: f64,
    /// Lk = Tw + 2π·Wr \[rad\].
    pub linking: f64,
}

/// How long the closing rays are, in rod lengths.
const RAY: f64 = 1e4;

/// The twisting of a chain evaluated at one configuration (base frame: the base tangent
/// is B's z).
pub(crate) fn twisting(kin: &Kinematics, length: f64) -> Twisting {
    let twist: f64 = kin.rotation_vectors.iter().map(|phi| phi.z).sum();
    let tip_tangent: Vector3<f64> = kin.tip.rotation.column(2).into();
    let writhe =
        2.0 * std::f64::consts::PI * writhe(&kin.shape, &Vector3::z(), &tip_tangent, length);
    Twisting {
        twist,
        writhe,
        linking: twist + writhe,
    }
}

/// Wr of the polygon `points` closed by the rays −`base` from its first point and `tip`
/// from its last (unit vectors), each `RAY`·`length` long; pairs of segments that share
/// a point or lie in one plane add nothing.
pub(crate) fn writhe(
    points: &[Vector3<f64>],
    base: &Vector3<f64>,
    tip: &Vector3<f64>,
    length: f64,
) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return 0.0;
    };
    let mut polygon = Vec::with_capacity(points.len() + 2);
    polygon.push(first - base * (RAY * length));
    polygon.extend_from_slice(points);
    polygon.push(last + tip * (RAY * length));
    let segments = polygon.len() - 1;
    let mut sum = 0.0;
    for i in 0..segments {
        for j in i + 2..segments {
            sum += solid_angle(&polygon[i], &polygon[i + 1], &polygon[j], &polygon[j + 1]);
        }
    }
    // Wr = Σ_{i≠j} Ω/4π = Σ_{i<j} Ω/2π
    sum / (2.0 * std::f64::consts::PI)
}

/// Ω of the segments p₁p₂ and p₃p₄ (\[KL00\] eq. 13).
fn solid_angle(p1: &Vector3<f64>, p2: &Vector3<f64>, p3: &Vector3<f64>, p4: &Vector3<f64>) -> f64 {
    let (r13, r14, r23, r24) = (p3 - p1, p4 - p1, p3 - p2, p4 - p2);
    let scale = (r13.norm() * r24.norm()).max(r14.norm() * r23.norm());
    let unit = |v: Vector3<f64>| {
        let n = v.norm();
        (n > 1e-14 * scale).then(|| v / n)
    };
    let (Some(n1), Some(n2), Some(n3), Some(n4)) = (
        unit(r13.cross(&r14)),
        unit(r14.cross(&r24)),
        unit(r24.cross(&r23)),
        unit(r23.cross(&r13)),
    ) else {
        return 0.0;
    };
    let asin = |x: f64| x.clamp(-1.0, 1.0).asin();
    let omega = asin(n1.dot(&n2)) + asin(n2.dot(&n3)) + asin(n3.dot(&n4)) + asin(n4.dot(&n1));
    let sign = (p4 - p3).cross(&(p2 - p1)).dot(&r13);
    if sign > 0.0 {
        omega
    } else if sign < 0.0 {
        -omega
    } else {
        0.0
    }
}

impl System {
    /// The twisting of a state of this system.
    pub(crate) fn twisting(&self, x: &State) -> Twisting {
        twisting(&self.chain(x.length).forward(&x.q), x.length)
    }

    /// Whether `x` keeps the linking `reference` to within π: a state reached from it
    /// without the centreline passing through itself does (a crossing changes it by 4π).
    /// Only a target given with its turns is held to it.
    pub(crate) fn keeps_linking(&self, reference: f64, x: &State) -> bool {
        if !self.counts_turns() {
            return true;
        }
        let found = self.twisting(x).linking;
        !found.is_finite()
            || !reference.is_finite()
            || (found - reference).abs() < std::f64::consts::PI
    }

    /// Whether the tip is a pose given with its turns, half a turn or more, on a spatial
    /// chain (where the solver keeps the linking; within half a turn SO(3)'s nearest
    /// representative is the rotation meant).
    pub(crate) fn counts_turns(&self) -> bool {
        matches!(self.kind, super::system::Kind::Pose(t)
            if t.rotation_vector.is_some_and(|phi| phi.norm() >= std::f64::consts::PI))
            && !self.model.is_planar()
    }
}

impl Solution {
    /// The twist, writhe and linking of this equilibrium (see [`Twisting`]). For clamps
    /// turned about their common axis by φ_z, `linking` is φ_z unless the solve passed the
    /// rod through itself; `twist` is φ_z while the rod stays straight.
    pub fn twisting(&self) -> Twisting {
        twisting(&self.chain.forward(&self.state.q), self.state.length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss's integral over two segments, (1/4π)∫∫ (t₁ × t₂)·(r₁ − r₂)/|r₁ − r₂|³ ds dt,
    /// by the midpoint rule on m × m points (error O(1/m²)).
    fn gauss(p1: &Vector3<f64>, p2: &Vector3<f64>, p3: &Vector3<f64>, p4: &Vector3<f64>) -> f64 {
        let m = 800;
        let (d1, d2) = (p2 - p1, p4 - p3);
        let cross = d1.cross(&d2);
        let mut sum = 0.0;
        for i in 0..m {
            let r1 = p1 + d1 * ((i as f64 + 0.5) / m as f64);
            for j in 0..m {
                let r2 = p3 + d2 * ((j as f64 + 0.5) / m as f64);
                let r = r1 - r2;
                sum += cross.dot(&r) / r.norm().powi(3);
            }
        }
        sum / (m * m) as f64 / (4.0 * std::f64::consts::PI)
    }

    #[test]
    fn the_solid_angle_of_two_segments_is_gausss_integral() {
        let pairs = [
            (
                Vector3::new(0.0, 0.0, 0.0),
                Vector3::new(1.0, 0.0, 0.0),
                Vector3::new(0.3, -0.5, 0.4),
                Vector3::new(0.6, 0.7, 0.5),
            ),
            (
                Vector3::new(0.1, 0.2, -0.3),
                Vector3::new(-0.4, 0.9, 0.2),
                Vector3::new(1.0, 1.0, 1.0),
                Vector3::new(0.2, -0.3, 1.5),
            ),
        ];
        for (p1, p2, p3, p4) in pairs {
            let exact = solid_angle(&p1, &p2, &p3, &p4) / (4.0 * std::f64::consts::PI);
            let quadrature = gauss(&p1, &p2, &p3, &p4);
            // the segments are 0.4–1 apart against lengths ≤ 1.3: the midpoint rule's
            // error at m = 800 is below 1e-6 of the integrand's scale
            assert!((exact - quadrature).abs() < 1e-6, "{exact} vs {quadrature}");
            assert!(exact.abs() > 1e-3, "a pair that adds something: {exact}");
        }
    }

    #[test]
    fn a_planar_or_straight_centreline_has_no_writhe() {
        let straight: Vec<_> = (0..5).map(|i| Vector3::new(0.0, 0.0, i as f64)).collect();
        assert_eq!(writhe(&straight, &Vector3::z(), &Vector3::z(), 4.0), 0.0);
        let planar: Vec<_> = (0..9)
            .map(|i| {
                let a = i as f64 * 0.5;
                Vector3::new(a.sin(), 0.0, 1.0 - a.cos())
            })
            .collect();
        let tip = (planar[8] - planar[7]).normalize();
        assert!(writhe(&planar, &Vector3::z(), &tip, 4.0).abs() < 1e-12);
    }
}
