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
    }
}

/// A target as a planar chain can reach it: the tip axis z turned about y by the angle of
/// its x–z projection, θ = atan2(z_x, z_z), and the position in the x–z plane. A planar
/// problem's targets are already so (the case format checks it); in an engine, bodies held
/// in a plane by their joints drift out of it by rounding, and the spatial pose error of
/// such a target would mix the ignored out-of-plane parts into the in-plane rows (the
/// Newton iteration then converges only linearly).
fn planar_target(t: &Target) -> Target {
    let angle = t.rotation[(0, 2)].atan2(t.rotation[(2, 2)]);
    let (s, c) = angle.sin_cos();
    Target {
        rotation: nalgebra::Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        position: Vector3::new(t.position.x, 0.0, t.position.z),
    }
}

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
    let check_reach = |p: &Vector3<f64>, reach: f64| {
        let distance = p.norm();
        if distance > reach {
            Err(SolveError::Unreachable { distance, reach })
        } else {
            Ok(())
        }
    };
    if problem.tip.holds_position()
        && !matches!(problem.tip, TipCondition::Guide { .. })
        && !problem.model.is_extensible()
    {
        return invalid(
            "model",
            format!(
                "the {} model cannot stretch, so a held tip position makes the straight rod singular; use an extensible model (planar-extensible, thin-extensible, full or auto)",
                problem.model
            ),
        );
    }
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
            check_reach(&t.position, reach(problem.model.is_extensible()))?;
            Kind::Pose(t)
        }
        TipCondition::Pin(p) => {
            let mut local = base_from_world * Point3::from(*p);
            if problem.model.is_planar() {
                local.y = 0.0;
            }
            check_reach(&local.coords, reach(problem.model.is_extensible()))?;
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
            check_reach(&t.position, *total_length)?;
            Kind::Guide(t, *total_length)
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
