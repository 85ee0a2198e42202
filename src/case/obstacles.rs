//! The case's `obstacles`, `friction` and `rod.contact_radius`, checked and made into an
//! [`Environment`]. Each error names its field (`obstacles[1].sphere.radius`).
//!
//! | case field | solver |
//! |---|---|
//! | `obstacles[i].plane` {point, normal} | [`Obstacle::Plane`] (normal scaled to unit length) |
//! | `obstacles[i].sphere` {center, radius} | [`Obstacle::Sphere`] |
//! | `obstacles[i].capsule` {a, b, radius} | [`Obstacle::Capsule`] |
//! | `obstacles[i].cuboid` {center, rotation, half_extents} | [`Obstacle::Cuboid`] |
//! | `friction` | [`Environment::friction`] |
//! | `rod.contact_radius` (default: the circle's radius) | [`Environment::radius`] |
//! | `self_contact` | [`Environment::self_contact`] |

use nalgebra::{Isometry3, Translation3};

use super::error::CaseError;
use super::fields::{positive, rotation, vector};
use super::input::{Case, ObstacleInput, SectionInput};
use crate::contact::{allowed_depth, Environment, Obstacle};

/// The environment of `case`, whose base frame is `world_from_base`: empty without
/// `obstacles` and `self_contact`. Rejects `friction` without obstacles, a negative or non-finite μ or radius,
/// degenerate shapes, a general section without `contact_radius`, and a base inside an
/// obstacle by more than [`allowed_depth`] (the clamped end could never leave it).
pub fn environment(
    case: &Case,
    world_from_base: &Isometry3<f64>,
) -> Result<Environment, CaseError> {
    let friction = match case.friction {
        None => 0.0,
        Some(mu) if mu.is_finite() && mu >= 0.0 => mu,
        Some(mu) => {
            return Err(CaseError::invalid(
                "friction",
                format!("must be a non-negative finite number (Coulomb's μ, 0 for none), got {mu}"),
            ))
        }
    };
    if case.obstacles.is_empty() && case.friction.is_some() {
        return Err(CaseError::invalid(
            "friction",
            "there are no `obstacles` for the rod to rub against; remove `friction` or add obstacles (the rod against itself is frictionless)",
        ));
    }
    if case.obstacles.is_empty() && !case.self_contact {
        if case.friction.is_some() {
            return Err(CaseError::invalid(
                "friction",
                "there are no `obstacles` for the rod to rub against; remove `friction` or add obstacles",
            ));
        }
        if let Some(r) = case.rod.contact_radius {
            non_negative("rod.contact_radius", r)?;
        }
        return Ok(Environment::none());
    }
    let radius = match (case.rod.contact_radius, &case.rod.section) {
        (Some(r), _) => non_negative("rod.contact_radius", r)?,
        (None, SectionInput::Circle(c)) => c.radius,
        (None, SectionInput::Tube(t)) => t.outer_radius,
        (None, SectionInput::Ellipse(e)) => e.semi_x.max(e.semi_y),
        (None, SectionInput::Rectangle(r)) => 0.5 * r.width.hypot(r.height),
        (None, SectionInput::General(_)) => {
            return Err(CaseError::invalid(
                "rod.contact_radius",
                "a `general` section has no outer radius: give the radius of the tube the obstacles see [m] (0 for the centreline)",
            ))
        }
    };
    if case.self_contact && radius <= 0.0 {
        return Err(CaseError::invalid(
            "rod.contact_radius",
            "`self_contact` needs a tube to keep apart: give a contact radius > 0 [m]",
        ));
    }
    let obstacles = case
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| obstacle(&format!("obstacles[{i}]"), o))
        .collect::<Result<Vec<_>, _>>()?;
    let base = world_from_base.translation.vector;
    // a base on a surface (the tube touching it, a few ulps deep) is accepted: up to 1 % of
    // the radius (`allowed_depth`), as the solver judges a converged rod
    let allowed = allowed_depth(radius, case.rod.length);
    for (i, o) in obstacles.iter().enumerate() {
        let gap = o.proximity(&base).distance - radius;
        if -gap > allowed {
            return Err(CaseError::invalid(
                format!("obstacles[{i}]"),
                format!(
                    "holds the rod's base point {:?} inside it ({:.3e} m deep, counting the contact radius {radius} m): the clamped end could never leave it; move the obstacle or the base",
                    base.as_slice(),
                    -gap
                ),
            ));
        }
    }
    Ok(Environment {
        obstacles,
        friction,
        obstacle_friction: Vec::new(),
        radius,
        self_contact: case.self_contact,
        whole_rod_compliance: false,
    })
}

fn obstacle(field: &str, input: &ObstacleInput) -> Result<Obstacle, CaseError> {
    Ok(match input {
        ObstacleInput::Plane(p) => {
            let normal = vector(&format!("{field}.plane.normal"), &p.normal)?;
            let norm = normal.norm();
            if !(norm > 1e-12 && norm.is_finite()) {
                return Err(CaseError::invalid(
                    format!("{field}.plane.normal"),
                    format!(
                        "must be a non-zero vector pointing out of the obstacle, towards the rod; got {:?}",
                        p.normal
                    ),
                ));
            }
            Obstacle::Plane {
                point: vector(&format!("{field}.plane.point"), &p.point)?,
                normal: normal / norm,
            }
        }
        ObstacleInput::Sphere(s) => Obstacle::Sphere {
            center: vector(&format!("{field}.sphere.center"), &s.center)?,
            radius: positive(&format!("{field}.sphere.radius"), s.radius, "m")?,
        },
        ObstacleInput::Capsule(c) => Obstacle::Capsule {
            a: vector(&format!("{field}.capsule.a"), &c.a)?,
            b: vector(&format!("{field}.capsule.b"), &c.b)?,
            radius: positive(&format!("{field}.capsule.radius"), c.radius, "m")?,
        },
        ObstacleInput::Cuboid(c) => {
            let center = vector(&format!("{field}.cuboid.center"), &c.center)?;
            let half = vector(&format!("{field}.cuboid.half_extents"), &c.half_extents)?;
            if !half.iter().all(|h| *h > 0.0) {
                return Err(CaseError::invalid(
                    format!("{field}.cuboid.half_extents"),
                    format!(
                        "must be 3 positive numbers [m] (half the box's side along each of its axes), got {:?}",
                        c.half_extents
                    ),
                ));
            }
            let r = match &c.rotation {
                None => Default::default(),
                Some(rows) => rotation(&format!("{field}.cuboid.rotation"), rows)?,
            };
            Obstacle::Cuboid {
                pose: Isometry3::from_parts(Translation3::from(center), r),
                half_extents: half,
            }
        }
    })
}

fn non_negative(field: &str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CaseError::invalid(
            field,
            format!("must be a non-negative finite number [m], got {value}"),
        ))
    }
}
