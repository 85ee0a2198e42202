//! `<rodchain:motor>`: the plain data ([`Motor`]) and its reader. Part of the `extension`
//! layer (above `xml`).

use crate::urdf::error::{UrdfError, XmlSite};
use crate::urdf::xml::Element;

/// What a motor drives its joint to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotorKind {
    /// `position`: a spring-damper to a target position.
    Position,
    /// `velocity`: a damper to a target velocity.
    Velocity,
}

/// `<rodchain:motor>`: a ForceBased motor on a joint's coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// Where it is written.
    pub site: XmlSite,
    /// `joint`: a URDF joint or a loop joint (revolute, continuous or prismatic).
    pub joint: String,
    /// `type`: `position` (default) or `velocity`.
    pub kind: MotorKind,
    /// `stiffness` (N·m/rad or N/m), position motors only.
    pub stiffness: f64,
    /// `damping` (N·m·s/rad or N·s/m).
    pub damping: f64,
    /// `target`: position (rad or m) or velocity (rad/s or m/s); default 0.
    pub target: f64,
    /// `max_force` (N·m or N); `None`: unbounded.
    pub max_force: Option<f64>,
}

/// Reads a `<rodchain:motor>`.
pub(crate) fn read(e: &Element<'_, '_>) -> Result<Motor, UrdfError> {
    e.check_attributes(&[
        "joint",
        "type",
        "stiffness",
        "damping",
        "target",
        "max_force",
    ])?;
    let kind = e
        .choice(
            "type",
            &[
                ("position", MotorKind::Position),
                ("velocity", MotorKind::Velocity),
            ],
        )?
        .unwrap_or(MotorKind::Position);
    let (stiffness, damping) = match kind {
        MotorKind::Position => {
            let k = e.positive("stiffness")?.ok_or_else(|| {
                e.error(
                    Some("stiffness"),
                    "is required for a position motor (N·m/rad or N/m, positive: rapier turns a zero-stiffness, zero-damping motor into a rigid lock)",
                )
            })?;
            (k, e.non_negative("damping")?.unwrap_or(0.0))
        }
        MotorKind::Velocity => {
            if e.text("stiffness").is_some() {
                return Err(e.error(Some("stiffness"), "applies only to a position motor"));
            }
            let c = e.positive("damping")?.ok_or_else(|| {
                e.error(
                    Some("damping"),
                    "is required for a velocity motor (N·m·s/rad or N·s/m, positive)",
                )
            })?;
            (0.0, c)
        }
    };
    Ok(Motor {
        site: e.site(),
        joint: e.required("joint")?.to_string(),
        kind,
        stiffness,
        damping,
        target: e.number("target")?.unwrap_or(0.0),
        max_force: e.positive("max_force")?,
    })
}
