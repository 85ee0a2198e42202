//! From a [`Problem`] in W to a [`System`] in the base frame: field checks, reach checks,
//! loads and targets moved into B.

use nalgebra::{Isometry3, Point3, Vector3};

use super::error::SolveError;
use super::loads::Loads;
use super::params::SolveParams;
use super::problem::{LoadFrame, Problem, TipCondition};
use super::system::{Kind, System, Target};

fn target_of(pose: &Isometry3<f64>) -> Target {
    Target {
        rotation: pose.rotation.to_rotation_matrix().into_inner(),
        position: pose.translation.vector,
        rotation_vector: None,
    }
}

/// A target as a planar chain can reach it: the tip axis z turned about y by the angle of
/// its x–z projection, θ = atan2(z_x, z_z), and the position in the x–z plane. A planar
/// problem's targets are already so (the case format checks it); in an engine, bodies held
/// in a plane by their joints drift out of it by rounding, and the spatial pose error of
/// such a target would mix the ignored out-of-plane parts into the in-plane rows (the
/// Newton iteration then converges only linearly).
/// A target given with its turns keeps the angle about y of its rotation vector (whole
/// turns included).
pub(crate) fn planar_target(t: &Target) -> Target {
    let angle = match t.rotation_vector {
        Some(phi) => phi.y,
        None => t.rotation[(0, 2)].atan2(t.rotation[(2, 2)]),
    };
    let (s, c) = angle.sin_cos();
    Target {
        rotation: nalgebra::Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        position: Vector3::new(t.position.x, 0.0, t.position.z),
        rotation_vector: t.rotation_vector.map(|_| Vector3::new(0.0, angle, 0.0)),
    }
}

/// How close to an inextensible rod's length a held tip may be (relative) before its axial
/// force is called indeterminate.
const INDETERMINATE: f64 = 1e-6;

/// Checks the problem's fields and puts it in the base frame.
pub(crate) fn system_of(problem: &Problem, params: &SolveParams) -> Result<System, SolveError> {
    let invalid =
        |field: &'static str, message: String| Err(SolveError::Invalid { field, message });
    let rod = &problem.rod;
    if problem.segments == 0 {
        return invalid("segments", "must be at least 1".into());
    }
    let positive = [
        ("rod.length", rod.length),
        ("rod.youngs_modulus", rod.material.youngs_modulus),
        ("rod.shear_modulus", rod.material.shear_modulus),
        ("rod.section.area", rod.section.area),
        ("rod.section.ixx", rod.section.ixx),
        ("rod.section.iyy", rod.section.iyy),
        ("rod.section.izz", rod.section.izz),
    ];
    for (field, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return invalid(
                field,
                format!("must be a positive finite number, got {value}"),
            );
        }
    }
    if !(rod.material.density.is_finite() && rod.material.density >= 0.0) {
        return invalid(
            "rod.density",
            format!(
                "must be a non-negative finite number, got {}",
                rod.material.density
            ),
        );
    }
    let base_from_world = problem.world_from_base.inverse();
    let gravity = base_from_world.rotation * problem.gravity;
    let mut loads = Loads {
        gravity,
        mass_per_length: rod.mass_per_length(),
        ..Loads::default()
    };
    let reach = |extensible: bool| {
        rod.length
            * if extensible {
                1.0 + params.max_axial_strain
            } else {
                1.0
            }
    };
    // An inextensible rod reaches a point at its full length only straight, and then
    // nothing determines its axial force (any tension balances): refuse that target alone.
    let extensible = problem.model.is_extensible();
    let check_reach = |p: &Vector3<f64>, reach: f64, field: &'static str| {
        let distance = p.norm();
        if distance > reach {
            return Err(SolveError::unreachable(distance, reach));
        }
        if !extensible && reach - distance <= INDETERMINATE * reach {
            return Err(SolveError::Invalid {
                field,
                message: format!(
                    "the target is {distance:.9} m from the base, within {INDETERMINATE:e} of the rod's length {reach} m: the {} model cannot stretch, so it reaches the target only straight, and then nothing determines its axial force; use an extensible model (planar-extensible, thin-extensible or full) or a target the rod can reach bent",
                    problem.model
                ),
            });
        }
        Ok(())
    };
    let in_plane = |t: Target| {
        if problem.model.is_planar() {
            planar_target(&t)
        } else {
            t
        }
    };
    let kind = match &problem.tip {
        TipCondition::Load { wrench, frame } => {
            match frame {
                LoadFrame::World => {
                    loads.tip_force = base_from_world.rotation * wrench.force;
                    loads.tip_couple = base_from_world.rotation * wrench.moment;
                }
                LoadFrame::Tip => loads.follower = *wrench,
            }
            Kind::Load
        }
        TipCondition::Pose(pose) => {
            let t = in_plane(target_of(&(base_from_world * pose)));
            check_reach(&t.position, reach(extensible), "tip.pose.position")?;
            Kind::Pose(t)
        }
        TipCondition::TurnedPose {
            position,
            rotation_vector,
        } => {
            if !rotation_vector.iter().all(|v| v.is_finite()) {
                return invalid(
                    "tip.pose.rotation_vector",
                    format!("must be 3 finite numbers, got {rotation_vector:?}"),
                );
            }
            // R_BT = R_BW exp(φ̂_W) R_WB = exp((R_BW φ_W)^)
            let phi = base_from_world.rotation * rotation_vector;
            let t = in_plane(Target {
                rotation: crate::math::so3::exp(&phi).into_inner(),
                position: (base_from_world * Point3::from(*position)).coords,
                rotation_vector: Some(phi),
            });
            check_reach(&t.position, reach(extensible), "tip.pose.position")?;
            Kind::Pose(t)
        }
        TipCondition::Pin(p) => {
            let mut local = base_from_world * Point3::from(*p);
            if problem.model.is_planar() {
                local.y = 0.0;
            }
            check_reach(&local.coords, reach(extensible), "tip.pin.position")?;
            Kind::Pin(local.coords)
        }
        TipCondition::Guide {
            world_from_guide,
            total_length,
        } => {
            if !(total_length.is_finite() && *total_length > 0.0) {
                return invalid(
                    "tip.guide.total_length",
                    format!("must be a positive finite number, got {total_length}"),
                );
            }
            let t = in_plane(target_of(&(base_from_world * world_from_guide)));
            if t.position.norm() > *total_length {
                return Err(SolveError::unreachable(t.position.norm(), *total_length));
            }
            Kind::Guide {
                target: t,
                total_length: *total_length,
            }
        }
    };
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if ![
        loads.tip_force,
        loads.tip_couple,
        loads.follower.force,
        loads.follower.moment,
        loads.gravity,
    ]
    .iter()
    .all(finite)
    {
        return invalid("tip.load", "loads and gravity must be finite".into());
    }
    Ok(System {
        rod: *rod,
        model: problem.model,
        segments: problem.segments,
        loads,
        kind,
        solver: params.linear_solver,
    })
}
