//! Tests of `contact::obstacle`.

use super::*;
use nalgebra::{Translation3, UnitQuaternion};

fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Plane {
            point: Vector3::new(0.1, -0.2, 0.3),
            normal: Vector3::new(1.0, 2.0, -2.0) / 3.0,
        },
        Obstacle::Sphere {
            center: Vector3::new(0.2, 0.1, -0.1),
            radius: 0.3,
        },
        Obstacle::Capsule {
            a: Vector3::new(-0.2, 0.0, 0.1),
            b: Vector3::new(0.3, 0.2, 0.0),
            radius: 0.15,
        },
        Obstacle::Cuboid {
            pose: Isometry3::from_parts(
                Translation3::new(0.05, -0.1, 0.2),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.7)),
            ),
            half_extents: Vector3::new(0.2, 0.1, 0.3),
        },
    ]
}

/// Points spread around the obstacles, inside and out, away from their medial axes.
fn points() -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                let v = Vector3::new(i as f64, j as f64, k as f64) / 6.0 * 1.2
                    - Vector3::repeat(0.6)
                    + Vector3::new(0.013, 0.007, -0.011);
                out.push(v);
            }
        }
    }
    out
}

#[test]
fn gradient_and_hessian_match_central_differences() {
    // Central differences with step h: error O(h² φ''') ≈ h²/d² ≤ 1e-8 here; rounding
    // ε/h ≈ 2e-10 (gradient) and ε/h² ≈ 2e-6·d⁻¹ (Hessian from gradient differences
    // of the analytic gradient, so ε/h only). Points within 4h of an edge or medial
    // set are skipped: there φ is not twice differentiable.
    let h = 1e-6;
    let mut checked = 0;
    for ob in obstacles() {
        for x in points() {
            let p = ob.proximity(&x);
            let mut near_kink = false;
            let mut grad = Vector3::zeros();
            let mut hess = Matrix3::zeros();
            for a in 0..3 {
                let mut e = Vector3::zeros();
                e[a] = 4.0 * h;
                let (pp, pm) = (ob.proximity(&(x + e)), ob.proximity(&(x - e)));
                if (pp.hessian - pm.hessian).norm() > 1e-3 * (1.0 + p.hessian.norm()) {
                    near_kink = true;
                }
                e[a] = h;
                let (fp, fm) = (ob.proximity(&(x + e)), ob.proximity(&(x - e)));
                grad[a] = (fp.distance - fm.distance) / (2.0 * h);
                hess.set_column(a, &((fp.normal - fm.normal) / (2.0 * h)));
            }
            if near_kink || p.distance.abs() < 1e-9 {
                continue;
            }
            checked += 1;
            assert!((grad - p.normal).norm() < 1e-7, "{ob:?} at {x:?}");
            assert!((p.normal.norm() - 1.0).abs() < 1e-12);
            let scale = 1.0 + p.hessian.norm();
            assert!(
                (hess - p.hessian).norm() < 1e-5 * scale,
                "{ob:?} at {x:?}: {hess} vs {}",
                p.hessian
            );
            // the closest point is on the surface: φ there is zero
            assert!(ob.proximity(&p.closest).distance.abs() < 1e-12);
        }
    }
    assert!(checked > 1000, "only {checked} points checked");
}

#[test]
fn distances_are_those_of_the_shapes() {
    let sphere = Obstacle::Sphere {
        center: Vector3::zeros(),
        radius: 1.0,
    };
    assert!((sphere.proximity(&Vector3::new(0.0, 3.0, 4.0)).distance - 4.0).abs() < 1e-15);
    let cap = Obstacle::Capsule {
        a: Vector3::zeros(),
        b: Vector3::new(0.0, 0.0, 2.0),
        radius: 0.5,
    };
    let side = cap.proximity(&Vector3::new(1.5, 0.0, 1.0));
    assert!((side.distance - 1.0).abs() < 1e-15);
    assert!((side.normal - Vector3::x()).norm() < 1e-15);
    let beyond = cap.proximity(&Vector3::new(0.0, 0.0, 3.0));
    assert!((beyond.distance - 0.5).abs() < 1e-15);
    let cube = Obstacle::Cuboid {
        pose: Isometry3::identity(),
        half_extents: Vector3::new(1.0, 2.0, 3.0),
    };
    let inside = cube.proximity(&Vector3::new(0.5, 0.0, 0.0));
    assert!((inside.distance + 0.5).abs() < 1e-15);
    assert_eq!(inside.normal, Vector3::x());
    let corner = cube.proximity(&Vector3::new(2.0, 3.0, 4.0));
    assert!((corner.distance - 3f64.sqrt()).abs() < 1e-15);
}

#[test]
fn transforming_moves_the_distance_field() {
    let iso = Isometry3::from_parts(
        Translation3::new(0.3, -0.2, 0.5),
        UnitQuaternion::from_scaled_axis(Vector3::new(-0.4, 0.9, 0.2)),
    );
    for ob in obstacles() {
        let moved = ob.transformed(&iso);
        for x in points().iter().step_by(17) {
            let y = (iso * Point3::from(*x)).coords;
            let (a, b) = (ob.proximity(x), moved.proximity(&y));
            assert!((a.distance - b.distance).abs() < 1e-14);
            assert!((iso.rotation * a.normal - b.normal).norm() < 1e-12);
        }
    }
}

#[test]
fn degenerate_points_get_a_unit_normal_and_no_curvature() {
    let cap = Obstacle::Capsule {
        a: Vector3::zeros(),
        b: Vector3::z(),
        radius: 0.2,
    };
    for x in [Vector3::new(0.0, 0.0, 0.5), Vector3::zeros(), Vector3::z()] {
        let p = cap.proximity(&x);
        assert!((p.normal.norm() - 1.0).abs() < 1e-15);
        assert!(p.normal.z.abs() < 1e-15, "normal {:?}", p.normal);
        assert_eq!(p.hessian, Matrix3::zeros());
        assert!((p.distance + 0.2).abs() < 1e-15);
    }
}
