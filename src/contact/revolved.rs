//! Convex solids of revolution (the cylinder and the cone, parry3d's and rapier's shapes
//! about their frame's y axis) as signed distance functions, optionally rounded
//! \[contact.md §1\].
//!
//! In the solid's frame a point y has the axial coordinate a = y₂ and the radial distance
//! ρ = ‖(y₁, y₃)‖, and φ(y) = f(ρ, a) with f the signed distance to the solid's profile, a
//! convex polygon in the (ρ, a) half-plane (a rectangle ρ ≤ R, |a| ≤ h for the cylinder; the
//! triangle under the line from the apex (0, h) to the rim (R, −h) for the cone). Mirrored
//! across the axis the profile is a convex polygon, so (the standard distance to a convex
//! polygon, e.g. Ericson, *Real-Time Collision Detection*, §5.1):
//!
//! ```text
//! outside:  f = min over the profile's edges of ‖q − c_edge(q)‖        q = (ρ, a)
//! inside:   f = max over the edges of n_edge·(q − p_edge)              (≤ 0)
//! ```
//!
//! (the mirrored edges are never nearer for ρ ≥ 0). With e_ρ the radial unit vector, e_a the
//! axis and f_ρ, f_a, f_ρρ, … the profile's derivatives, the chain rule through ρ gives
//!
//! ```text
//! ∇φ  = f_ρ e_ρ + f_a e_a
//! ∇²φ = [e_ρ e_a] ∇²f [e_ρ e_a]ᵀ + (f_ρ/ρ) (I − e_ρe_ρᵀ − e_ae_aᵀ)
//! ```
//!
//! where ∇²f is 0 along an edge or inside, (I − n nᵀ)/d at a vertex (d the distance to it).
//! On the axis (ρ → 0) f_ρ/ρ is replaced by its limit f_ρρ. A rounded solid (border radius
//! b, parry3d's `RoundCylinder`, `RoundCone`) has φ − b, with the same normal and Hessian.

use nalgebra::{Isometry3, Matrix2, Matrix3, Vector2, Vector3};

use super::obstacle::Proximity;

/// Which solid of revolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Profile {
    /// The rectangle ρ ≤ R, |a| ≤ h.
    Cylinder,
    /// The triangle with apex (0, h) and rim (R, −h).
    Cone,
}

impl Profile {
    /// The profile's boundary edges off the axis, walked clockwise in (ρ, a) (the solid on
    /// their right).
    fn edges(self, h: f64, r: f64) -> Vec<(Vector2<f64>, Vector2<f64>)> {
        match self {
            Profile::Cylinder => vec![
                (Vector2::new(0.0, h), Vector2::new(r, h)),
                (Vector2::new(r, h), Vector2::new(r, -h)),
                (Vector2::new(r, -h), Vector2::new(0.0, -h)),
            ],
            Profile::Cone => vec![
                (Vector2::new(0.0, h), Vector2::new(r, -h)),
                (Vector2::new(r, -h), Vector2::new(0.0, -h)),
            ],
        }
    }
}

/// f, ∇f, ∇²f of the profile at q = (ρ, a) (ρ ≥ 0).
fn profile_distance(
    profile: Profile,
    h: f64,
    r: f64,
    q: &Vector2<f64>,
) -> (f64, Vector2<f64>, Matrix2<f64>) {
    let edges = profile.edges(h, r);
    // walked clockwise, the outward normal is the edge turned left: (−dₐ, d_ρ)/‖d‖
    let outward = |(p, e): &(Vector2<f64>, Vector2<f64>)| {
        let d = e - p;
        Vector2::new(-d.y, d.x).normalize()
    };
    let signed: Vec<f64> = edges
        .iter()
        .map(|edge| outward(edge).dot(&(q - edge.0)))
        .collect();
    let inside = signed.iter().all(|s| *s <= 0.0);
    if inside {
        let (k, f) = signed
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        return (f, outward(&edges[k]), Matrix2::zeros());
    }
    let mut best = (f64::INFINITY, Vector2::zeros(), Matrix2::zeros());
    for (p, e) in &edges {
        let d = e - p;
        let t = ((q - p).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let c = p + d * t;
        let diff = q - c;
        let dist = diff.norm();
        if dist < best.0 {
            let n = if dist > 0.0 {
                diff / dist
            } else {
                outward(&(*p, *e))
            };
            // an end on the axis of an edge across it is no vertex (its mirror continues it)
            let end = if t <= 0.0 { p } else { e };
            let through_axis = end.x == 0.0 && d.y == 0.0;
            let hess = if t > 0.0 && t < 1.0 || dist == 0.0 || through_axis {
                Matrix2::zeros()
            } else {
                (Matrix2::identity() - n * n.transpose()) / dist
            };
            best = (dist, n, hess);
        }
    }
    best
}

/// φ, ∇φ, ∇²φ at x of the solid of revolution `profile` with frame `pose` (axis its y),
/// half height h, radius R and border radius `rounding`.
pub(crate) fn proximity(
    profile: Profile,
    pose: &Isometry3<f64>,
    h: f64,
    r: f64,
    rounding: f64,
    x: &Vector3<f64>,
) -> Proximity {
    let rot = pose.rotation.to_rotation_matrix().into_inner();
    let y = rot.transpose() * (x - pose.translation.vector);
    let radial = Vector3::new(y.x, 0.0, y.z);
    let rho = radial.norm();
    let axis = Vector3::y();
    let e_rho = if rho > 1e-300 {
        radial / rho
    } else {
        Vector3::x()
    };
    let (f, g, h2) = profile_distance(profile, h, r, &Vector2::new(rho, y.y));
    let normal_local = e_rho * g.x + axis * g.y;
    // f_ρ/ρ, or its limit f_ρρ on the axis (scale-free test: ρ against the solid's size)
    let azimuthal = if rho > 1e-12 * (h + r) {
        g.x / rho
    } else {
        h2[(0, 0)]
    };
    let basis = nalgebra::Matrix3x2::from_columns(&[e_rho, axis]);
    let hess_local = basis * h2 * basis.transpose()
        + (Matrix3::identity() - e_rho * e_rho.transpose() - axis * axis.transpose()) * azimuthal;
    let normal = rot * normal_local;
    let distance = f - rounding;
    Proximity {
        distance,
        normal,
        closest: x - normal * distance,
        hessian: rot * hess_local * rot.transpose(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn cylinder_distances_are_the_closed_forms() {
        let pose = Isometry3::identity();
        let at = |x: Vector3<f64>| proximity(Profile::Cylinder, &pose, 0.5, 0.2, 0.0, &x);
        // beside: ρ − R; above: a − h; beyond the rim: the distance to the circle
        assert!((at(Vector3::new(0.5, 0.1, 0.0)).distance - 0.3).abs() < 1e-15);
        assert!((at(Vector3::new(0.0, 0.9, 0.1)).distance - 0.4).abs() < 1e-15);
        let rim = at(Vector3::new(0.0, 0.8, 0.6));
        assert!((rim.distance - (0.3f64.powi(2) + 0.4f64.powi(2)).sqrt()).abs() < 1e-15);
        // inside: the nearer of the side and the end faces
        assert!((at(Vector3::new(0.15, 0.0, 0.0)).distance + 0.05).abs() < 1e-15);
        assert!((at(Vector3::new(0.0, 0.45, 0.0)).distance + 0.05).abs() < 1e-15);
    }

    #[test]
    fn cone_distances_are_the_closed_forms() {
        let pose = Isometry3::identity();
        let (h, r) = (0.3, 0.4); // slant from (0, 0.3) to (0.4, −0.3): length 0.721
        let at = |x: Vector3<f64>| proximity(Profile::Cone, &pose, h, r, 0.0, &x);
        // above the apex: the distance to the apex
        assert!((at(Vector3::new(0.0, 0.5, 0.0)).distance - 0.2).abs() < 1e-15);
        // below the base disc
        assert!((at(Vector3::new(0.1, -0.5, 0.0)).distance - 0.2).abs() < 1e-15);
        // beside the slant: along its outward normal (1.5, 1)/‖·‖ in (ρ, a) from the
        // slant's midpoint (0.2, 0)
        let n = Vector2::new(0.6, 0.4) / 0.52f64.sqrt();
        let q = Vector2::new(0.2, 0.0) + n * 0.05;
        let p = at(Vector3::new(0.0, q.y, q.x));
        assert!((p.distance - 0.05).abs() < 1e-15, "{p:?}");
        assert!((p.normal - Vector3::new(0.0, n.y, n.x)).norm() < 1e-14);
    }

    #[test]
    fn gradient_and_hessian_match_central_differences() {
        // h = 1e-6: truncation h²·φ''' ≈ h²/d² ≤ 1e-8 at d ≥ 1e-2, rounding ε/h ≈ 2e-10;
        // points within 4h of a kink of ∇²φ (an edge's end, the inside's medial set) skipped
        let pose = Isometry3::from_parts(
            Translation3::new(0.1, -0.3, 0.2),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.2, 0.9)),
        );
        let step = 1e-6;
        let mut checked = 0;
        for profile in [Profile::Cylinder, Profile::Cone] {
            let phi = |x: &Vector3<f64>| proximity(profile, &pose, 0.25, 0.15, 0.01, x);
            for i in 0..9 {
                for j in 0..9 {
                    for k in 0..9 {
                        let x = pose.translation.vector
                            + Vector3::new(i as f64, j as f64, k as f64) / 8.0 * 0.8
                            - Vector3::repeat(0.4)
                            + Vector3::new(0.0031, -0.0017, 0.0023);
                        let p = phi(&x);
                        let mut grad = Vector3::zeros();
                        let mut hess = Matrix3::zeros();
                        let mut kink = false;
                        for a in 0..3 {
                            let mut e = Vector3::zeros();
                            e[a] = 4.0 * step;
                            if (phi(&(x + e)).hessian - phi(&(x - e)).hessian).norm()
                                > 1e-3 * (1.0 + p.hessian.norm())
                            {
                                kink = true;
                            }
                            e[a] = step;
                            let (fp, fm) = (phi(&(x + e)), phi(&(x - e)));
                            grad[a] = (fp.distance - fm.distance) / (2.0 * step);
                            hess.set_column(a, &((fp.normal - fm.normal) / (2.0 * step)));
                        }
                        if kink || p.distance.abs() < 1e-3 {
                            continue;
                        }
                        checked += 1;
                        assert!((grad - p.normal).norm() < 1e-7, "{profile:?} {x:?}");
                        let scale = 1.0 + p.hessian.norm();
                        assert!(
                            (hess - p.hessian).norm() < 1e-5 * scale,
                            "{profile:?} {x:?}: {hess} vs {}",
                            p.hessian
                        );
                        let back = phi(&p.closest).distance;
                        assert!(
                            back.abs() < 1e-12,
                            "{profile:?}: closest point off by {back}"
                        );
                    }
                }
            }
        }
        assert!(checked > 800, "only {checked} points checked");
    }
}
