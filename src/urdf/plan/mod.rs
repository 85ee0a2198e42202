//! The plan: the robot and its rodchain elements checked against each other and turned
//! into plain rod and joint descriptions, before anything touches a world. The `plan` layer
//! of `urdf`, above `robot` and `extension`, below `description` and `insert`.
//!
//! | file | holds |
//! |---|---|
//! | `rod` | one planned rod ([`RodPlan`], [`TipPlan`]) and how its rod and tip are made |
//! | `flexible` | one `<rodchain:flexible>` checked against the robot |
//! | `joints` | the loop joints and motors checked |
//! | `planar` | the mechanism's planarity (`model="auto"`, rules 1 and 2) |
//! | `robot_plan` | the whole file's [`Plan`] |

mod flexible;
mod joints;
mod planar;
mod robot_plan;
mod rod;

pub(crate) use planar::AXIS_TOLERANCE;
pub(crate) use robot_plan::{plan, Plan};
pub(crate) use rod::TipPlan;
