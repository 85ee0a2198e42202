//! `<rodchain:loop_joint>`: the plain data ([`LoopJoint`]) and its reader. Part of the
//! `extension` layer (above `xml`).

use nalgebra::{Isometry3, Vector3};

use crate::urdf::error::{UrdfError, XmlSite};
use crate::urdf::xml::Element;

/// The joint types a `<rodchain:loop_joint>` may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopJointKind {
    /// One rotation about the axis, without limits.
    Revolute,
    /// The same as `Revolute` (URDF's name for an unlimited revolute joint).
    Continuous,
    /// One translation along the axis.
    Prismatic,
    /// No relative motion.
    Fixed,
    /// Three rotations about the origin (a ball joint).
    Spherical,
}

/// `<rodchain:loop_joint>`: a joint URDF's tree cannot hold, added after loading.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopJoint {
    /// Where it is written.
    pub site: XmlSite,
    /// `name`.
    pub name: String,
    /// `type`.
    pub kind: LoopJointKind,
    /// `parent` link.
    pub parent: String,
    /// `child` link.
    pub child: String,
    /// `<origin xyz rpy>`: the joint frame in the parent link's frame.
    pub parent_from_joint: Isometry3<f64>,
    /// `<axis xyz>` (unit, joint frame; default x).
    pub axis: Vector3<f64>,
}

/// Reads a `<rodchain:loop_joint>` with its `<origin>` and `<axis>`.
pub(crate) fn read(e: &Element<'_, '_>) -> Result<LoopJoint, UrdfError> {
    e.check_attributes(&["name", "type", "parent", "child"])?;
    let kinds = [
        ("revolute", LoopJointKind::Revolute),
        ("continuous", LoopJointKind::Continuous),
        ("prismatic", LoopJointKind::Prismatic),
        ("fixed", LoopJointKind::Fixed),
        ("spherical", LoopJointKind::Spherical),
    ];
    let kind = e.choice("type", &kinds)?.ok_or_else(|| {
        e.error(
            Some("type"),
            "is required: `revolute`, `continuous`, `prismatic`, `fixed` or `spherical`",
        )
    })?;
    let children = e.children(&["origin", "axis"], None)?;
    let parent_from_joint = match Element::find(&children, "origin") {
        Some(o) => {
            o.check_attributes(&["xyz", "rpy"])?;
            o.xyz_rpy()?
        }
        None => Isometry3::identity(),
    };
    let axis = match Element::find(&children, "axis") {
        Some(a) => {
            a.check_attributes(&["xyz"])?;
            let v = a
                .vec3("xyz")?
                .ok_or_else(|| a.error(Some("xyz"), "is required: the axis, e.g. \"0 1 0\""))?;
            let n = v.norm();
            if n < 1e-12 {
                return Err(a.error(Some("xyz"), "the axis must not be zero"));
            }
            v / n
        }
        None => Vector3::x(),
    };
    Ok(LoopJoint {
        site: e.site(),
        name: e.required("name")?.to_string(),
        kind,
        parent: e.required("parent")?.to_string(),
        child: e.required("child")?.to_string(),
        parent_from_joint,
        axis,
    })
}
