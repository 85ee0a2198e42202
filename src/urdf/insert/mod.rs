//! The second phase of loading: a [`UrdfDescription`](crate::urdf::UrdfDescription) put
//! into a rapier world and rod set, every handle handed back in a
//! [`UrdfScene`](crate::urdf::UrdfScene). The `insert` layer of `urdf`, above
//! `description` and `scene`; the only layer that touches a world.
//!
//! | file | holds |
//! |---|---|
//! | `options` | [`UrdfLoadOptions`] |
//! | `rigid` | steps 1–2: the rigid robot through rapier3d-urdf, placed and typed |
//! | `joints` | steps 3–4: loop joints and motors |
//! | `rods` | step 5: the rods, with `model="auto"` resolved |
//! | `steps` | [`insert`], the steps in order |

mod joints;
mod options;
mod rigid;
mod rods;
mod steps;
mod time_step;

pub use options::UrdfLoadOptions;
pub use steps::insert;
