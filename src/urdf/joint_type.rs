//! What a joint lets move: the one mapping from a joint's type (a URDF `<joint type>`, or a
//! `<rodchain:loop_joint type>`, which is a URDF joint outside the tree) to its coordinates,
//! and URDF's names of the types. Part of the `robot` layer (above `extension`); the plan's
//! checks, the planarity rule and the insertion of joints and motors all ask it.

use rapier3d::prelude::JointAxis;
use rapier3d_urdf::urdf_rs::JointType;

use super::extension::LoopJointKind;

/// The one coordinate of a revolute, continuous or prismatic joint, in the rapier joint
/// frame rapier3d-urdf builds: its x axis is the URDF `<axis>` (the minimal rotation taking
/// x to the axis, on both bodies), so the coordinate is AngX or LinX.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointDof {
    /// The angle (rad) of the child about the axis, right-handed, 0 at load.
    Revolute,
    /// The child's displacement (m) along the axis, 0 at load.
    Prismatic,
}

impl JointDof {
    /// The rapier joint axis of the coordinate.
    pub fn axis(&self) -> JointAxis {
        match self {
            JointDof::Revolute => JointAxis::AngX,
            JointDof::Prismatic => JointAxis::LinX,
        }
    }
}

/// What a joint of some type lets move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mobility {
    /// Nothing (`fixed`).
    Fixed,
    /// One coordinate (`revolute`, `continuous`, `prismatic`).
    One(JointDof),
    /// More than one coordinate (`floating`, `planar`, `spherical`).
    Several,
}

impl Mobility {
    /// The joint's one coordinate, if it has exactly one.
    pub(crate) fn dof(self) -> Option<JointDof> {
        match self {
            Mobility::One(dof) => Some(dof),
            Mobility::Fixed | Mobility::Several => None,
        }
    }
}

/// What a joint of type `t` lets move.
pub(crate) fn mobility(t: &JointType) -> Mobility {
    match t {
        JointType::Fixed => Mobility::Fixed,
        JointType::Revolute | JointType::Continuous => Mobility::One(JointDof::Revolute),
        JointType::Prismatic => Mobility::One(JointDof::Prismatic),
        JointType::Floating | JointType::Planar | JointType::Spherical => Mobility::Several,
    }
}

/// URDF's name of a joint type.
pub(crate) fn type_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// The URDF joint type a loop joint has (a loop joint is a URDF joint that closes a loop).
pub(crate) fn loop_joint_type(kind: LoopJointKind) -> JointType {
    match kind {
        LoopJointKind::Revolute => JointType::Revolute,
        LoopJointKind::Continuous => JointType::Continuous,
        LoopJointKind::Prismatic => JointType::Prismatic,
        LoopJointKind::Fixed => JointType::Fixed,
        LoopJointKind::Spherical => JointType::Spherical,
    }
}
