//! A cantilever whose tip meets a wall, the plane x = d (the obstacle on x ≥ d, its normal
//! −e_x towards the rod), by the elliptic-integral elastica ([`crate::elastica`]).
//!
//! **Frictionless.** Under a tip force P e_x the free tip would reach x_free(P). When
//! x_free(P) > d the wall holds the tip at x = d with a reaction R e_x pointing at the rod
//! (R ≥ 0, along −e_x: a frictionless wall pushes along its normal only), and the rod is the
//! elastica whose *reduced* tip force P − R puts the tip on the wall:
//! x_tip(P − R) = d, solved for R by Brent's method.
//!
//! **Friction.** A tip held at a point c of the wall is a pinned cantilever: the total tip
//! force F with tip(F) = c (a 2-D root of the elastica, Newton's method) gives the wall's
//! force W = F − P with normal part N = −W_x ≥ 0 and tangential part T = W_z. Coulomb: the
//! tip sticks at c when |T| ≤ μN. Otherwise it slips along the wall, against T's pull, to the
//! point z where |W_z| = μN with W_z of T's sign (friction at its limit opposes the slip):
//! a 1-D root in z.

use crate::elastica::{cantilever_tip_force, ElasticaTip};
use crate::{brent, RefResult, ReferenceError};
use nalgebra::{DVector, Vector3};

/// A tip stopped by a frictionless wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// R (N): the wall's force on the rod is −R e_x (zero when the tip does not reach).
    pub reaction: f64,
    /// The tip (on the wall when R > 0).
    pub tip: ElasticaTip,
    /// The tip force at which the free tip just reaches the wall (N).
    pub touching_force: f64,
}

/// The frictionless wall x = `wall_x` (for the centreline: a tube of radius r meets a
/// plane at d when its centreline is at d − r) against a cantilever of `length` and `ei`
/// under the tip force `force_x` e_x (`force_x` > 0, 0 < `wall_x` < `length`).
pub fn frictionless(length: f64, ei: f64, force_x: f64, wall_x: f64) -> RefResult<Wall> {
    if !(force_x > 0.0 && wall_x > 0.0 && wall_x < length) {
        return Err(ReferenceError::InvalidInput(
            "need force_x > 0 and 0 < wall_x < length",
        ));
    }
    let x_of = |p: f64| cantilever_tip_force(length, ei, p, 0.0).map(|t| t.position.x);
    let free = cantilever_tip_force(length, ei, force_x, 0.0)?;
    // the tip force that just reaches the wall: x_tip(P) = d (x_tip grows with P)
    let mut hi = force_x.max(ei / (length * length));
    while x_of(hi)? < wall_x {
        hi *= 2.0;
        if hi > 1e6 * ei / (length * length) {
            return Err(ReferenceError::InvalidInput("the wall is out of reach"));
        }
    }
    let reach = |p: f64| x_of(p).map(|x| x - wall_x).unwrap_or(f64::NAN);
    let touching_force = brent(reach, 0.0, hi, 1e-15 * hi, "touching force")?;
    if free.position.x <= wall_x {
        return Ok(Wall {
            reaction: 0.0,
            tip: free,
            touching_force,
        });
    }
    let tip = cantilever_tip_force(length, ei, touching_force, 0.0)?;
    Ok(Wall {
        reaction: force_x - touching_force,
        tip,
        touching_force,
    })
}

/// The wall's force W = (W_x, W_z) on a tip held at `point` = (x, z) under the tip force
/// `tip_force` = (P_x, P_z), and the tip's angle.
pub fn held_at(
    length: f64,
    ei: f64,
    tip_force: (f64, f64),
    point: (f64, f64),
) -> RefResult<((f64, f64), f64)> {
    let scale = ei / (length * length);
    let tip = |f: &DVector<f64>| -> RefResult<ElasticaTip> {
        cantilever_tip_force(length, ei, f[0] * scale, f[1] * scale)
    };
    let residual = |f: &DVector<f64>| match tip(f) {
        Ok(t) => DVector::from_vec(vec![
            (t.position.x - point.0) / length,
            (t.position.z - point.1) / length,
        ]),
        Err(_) => DVector::from_element(2, f64::NAN),
    };
    // linear start: x = F_x L³/3EI, no axial force
    let start = DVector::from_vec(vec![3.0 * point.0 / length, 0.0]);
    let h = DVector::from_element(2, 1e-6);
    let f = super::newton(residual, start, &h, 1e-14, "tip held at a point")?;
    let t = tip(&f)?;
    let total = (f[0] * scale, f[1] * scale);
    Ok(((total.0 - tip_force.0, total.1 - tip_force.1), t.angle))
}

/// What friction does to a tip held at `anchor_z` on the wall x = `wall_x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Friction {
    /// |T| ≤ μN: the tip stays.
    Stick {
        /// The wall's force (W_x, W_z) on the rod (N).
        wall_force: (f64, f64),
    },
    /// The tip slipped to `tip_z`, where |W_z| = μN.
    Slip {
        /// Where the tip came to rest on the wall (m).
        tip_z: f64,
        /// The wall's force (W_x, W_z) on the rod (N).
        wall_force: (f64, f64),
    },
}

impl Friction {
    /// The wall's force on the rod.
    pub fn wall_force(&self) -> (f64, f64) {
        match self {
            Friction::Stick { wall_force } | Friction::Slip { wall_force, .. } => *wall_force,
        }
    }
}

/// The tip of a cantilever under `tip_force`, held by Coulomb friction μ = `mu` at the
/// point (`wall_x`, `anchor_z`) of the wall where it came to rest before.
pub fn with_friction(
    length: f64,
    ei: f64,
    tip_force: (f64, f64),
    wall_x: f64,
    anchor_z: f64,
    mu: f64,
) -> RefResult<Friction> {
    let (w, _) = held_at(length, ei, tip_force, (wall_x, anchor_z))?;
    let (normal, tangential) = (-w.0, w.1);
    if normal < 0.0 {
        return Err(ReferenceError::InvalidInput(
            "the wall would have to pull the tip",
        ));
    }
    if tangential.abs() <= mu * normal {
        return Ok(Friction::Stick { wall_force: w });
    }
    // slip against T's pull until W_z = sign(T) μ N
    let sign = tangential.signum();
    let excess = |z: f64| match held_at(length, ei, tip_force, (wall_x, z)) {
        Ok((w, _)) => w.1 - sign * mu * (-w.0),
        Err(_) => f64::NAN,
    };
    let mut far = anchor_z;
    let step = 1e-3 * length;
    let mut k = 0;
    while excess(far) * excess(anchor_z) > 0.0 {
        far -= sign * step * f64::from(1 << k.min(20));
        k += 1;
        if k > 40 {
            return Err(ReferenceError::NoBracket("slip position"));
        }
    }
    let (a, b) = if far < anchor_z {
        (far, anchor_z)
    } else {
        (anchor_z, far)
    };
    let tip_z = brent(excess, a, b, 1e-15 * length, "slip position")?;
    let (wall_force, _) = held_at(length, ei, tip_force, (wall_x, tip_z))?;
    Ok(Friction::Slip { tip_z, wall_force })
}

/// The tip position of a [`Wall`] as a vector (for callers that compare points).
pub fn tip_point(wall: &Wall) -> Vector3<f64> {
    wall.tip.position
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_deflections_follow_beam_theory() {
        // x = (P − R) L³/3EI = d → R = P − 3EI d/L³, to O((d/L)²) relative.
        let (l, ei): (f64, f64) = (1.0, 1.0);
        let d = 1e-4;
        let p = 2.0 * 3.0 * ei * d / l.powi(3);
        let wall = frictionless(l, ei, p, d).expect("wall");
        let linear = p - 3.0 * ei * d / l.powi(3);
        assert!((wall.reaction - linear).abs() < 1e-6 * p, "{wall:?}");
        assert!((wall.tip.position.x - d).abs() < 1e-15);
    }

    #[test]
    fn below_the_touching_force_the_wall_carries_nothing() {
        let wall = frictionless(1.0, 1.0, 0.5, 0.3).expect("wall");
        assert_eq!(wall.reaction, 0.0);
        assert!(wall.touching_force > 0.5);
        let reached = frictionless(1.0, 1.0, 4.0, 0.3).expect("wall");
        assert!((reached.reaction - (4.0 - reached.touching_force)).abs() < 1e-15);
        assert!((reached.tip.position.x - 0.3).abs() < 1e-13);
    }

    #[test]
    fn a_tip_held_where_the_frictionless_wall_left_it_needs_no_friction() {
        let (l, ei, p, d) = (1.0, 1.0, 4.0, 0.3);
        let wall = frictionless(l, ei, p, d).expect("wall");
        let (w, _) = held_at(l, ei, (p, 0.0), (d, wall.tip.position.z)).expect("held");
        assert!(
            (w.0 + wall.reaction).abs() < 1e-9,
            "{w:?} vs {}",
            wall.reaction
        );
        assert!(w.1.abs() < 1e-9);
    }

    #[test]
    fn friction_sticks_within_the_cone_and_slips_to_its_edge() {
        let (l, ei, p, d) = (1.0, 1.0, 4.0, 0.3);
        let z0 = frictionless(l, ei, p, d).expect("wall").tip.position.z;
        // a small push along the wall is held by μ = 0.5
        let stick = with_friction(l, ei, (p, 0.2), d, z0, 0.5).expect("stick");
        let Friction::Stick { wall_force } = stick else {
            panic!("expected stick, got {stick:?}");
        };
        assert!(wall_force.1.abs() <= 0.5 * -wall_force.0);
        // a larger one slips, to where friction is at its limit
        let slip = with_friction(l, ei, (p, 2.0), d, z0, 0.2).expect("slip");
        let Friction::Slip { tip_z, wall_force } = slip else {
            panic!("expected slip, got {slip:?}");
        };
        assert!((wall_force.1.abs() - 0.2 * -wall_force.0).abs() < 1e-9);
        // pushed along +z, the tip moves along +z and friction points along −z
        assert!(tip_z > z0 && wall_force.1 < 0.0, "{slip:?}");
    }
}
