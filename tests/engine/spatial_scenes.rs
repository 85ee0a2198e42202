//! Spatial scenes from URDF, each against independent references: the paper's experiment
//! rig (`urdf/glass_fiber_rig.urdf`: a six-axis arm holding a 950 mm glass-fibre rod's tip
//! through a force/torque sensor) and a parallel continuum manipulator
//! (`urdf/tripod.urdf`: three rods on carriages holding a platform). The scenes' support
//! code (the arm's kinematics, the rig's path, shooting) is shared with their examples.
//!
//! The 10⁴-step runs are ignored tests:
//! `cargo test --release --test engine spatial_scenes -- --ignored`.
#![cfg(feature = "urdf")]

#[path = "../../examples/scenes/rig.rs"]
mod rig;
#[path = "../../examples/scenes/rig_checks.rs"]
mod rig_checks;
#[path = "../../examples/scenes/serial_arm.rs"]
mod serial_arm;
#[path = "../../examples/scenes/shooting.rs"]
mod shooting;

#[path = "spatial_scenes/glass_fiber_rig.rs"]
mod glass_fiber_rig;
#[path = "../../examples/scenes/tripod.rs"]
mod tripod;

#[path = "spatial_scenes/tripod.rs"]
mod tripod_scene;
