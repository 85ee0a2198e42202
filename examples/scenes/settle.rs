//! Every shipped scene settled at its initial motor targets, with its rods and with the rods
//! made rigid links: the runs behind `examples/coupling_scenes.rs` and
//! `tests/engine/scene_table.rs`. A world as `rodchain simulate` makes it (gravity −9.81 m/s²
//! along z, rapier at `substeps` × `sweeps`), `Rods::step` every step for the flexible scene,
//! `PhysicsWorld::step` for the rigid twin; the accuracy at rest is read at the end
//! (`settle_checks`).
#![allow(dead_code, reason = "shared by an example and a test; each uses part")]

use std::path::Path;
use std::time::Instant;

use rapier3d::prelude::{PhysicsWorld, RigidBodyActivation, Vector};
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions, UrdfScene};

#[path = "settle_checks.rs"]
mod checks;

pub use checks::{hanging_force_error, motor_error, shot_tip_error, MotorError};

/// One run's settled figures ("—" in the table where a field is `None`).
#[derive(Clone, Debug)]
pub struct Settled {
    /// No body farther than 10 m from the origin, none with a non-finite position.
    pub bounded: bool,
    /// Rod solves that failed over the run (`StepReport::failed`).
    pub failed: usize,
    /// The most rapier substeps (the world steps `Rods::step` divided a step into × rapier's
    /// `num_solver_iterations`) and Gauss–Seidel sweeps a step used.
    pub used: (usize, usize),
    /// Motors against statics (`None`: no motor whose effort statics determines).
    pub motors: Option<MotorError>,
    /// Bodies that rods alone hold: the largest |Σ rods' reactions + own weight| / weight.
    pub hanging: Option<f64>,
    /// A body on one clamped rod: |rod tip − shooting's tip| \[m\].
    pub tip: Option<f64>,
    /// Wall time per step, rods and rapier \[µs\].
    pub micros: f64,
}

/// A world under gravity −9.81 m/s² along z at `dt` with `substeps` × `sweeps`.
pub fn world_with(dt: f64, substeps: usize, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

/// The shipped scenes: every `*.urdf` in the crate's `urdf/` directory, by name, with its
/// text.
pub fn shipped_scenes() -> Result<Vec<(String, String)>, String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf");
    let mut scenes = Vec::new();
    for entry in std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let path = entry.map_err(|e| e.to_string())?.path();
        if path.extension().is_some_and(|e| e == "urdf") {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let name = path
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned());
            scenes.push((name, text));
        }
    }
    scenes.sort();
    Ok(scenes)
}

/// The end of the element starting at `at` (just past its `/>` or its `</tag>`).
fn element_end(text: &str, at: usize, tag: &str) -> Option<usize> {
    let open = at + text[at..].find('>')?;
    if text[..open].ends_with('/') {
        return Some(open + 1);
    }
    let close = format!("</{tag}>");
    Some(at + text[at..].find(&close)? + close.len())
}

/// The value of attribute `name` in the start tag at `at`.
fn attribute<'a>(text: &'a str, at: usize, name: &str) -> Option<&'a str> {
    let tag = &text[at..at + text[at..].find('>')?];
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// The rigid twin of a scene: each `<rodchain:flexible>` element removed and its link given
/// the rod's mass and inertia as an `<inertial>` (the straight rod along the link frame's +z,
/// of length L and mass ρAL at z = L/2; I_xx = ρL·I_x + mL²/12, I_yy = ρL·I_y + mL²/12,
/// I_zz = ρL·(I_x + I_y) about its centre; a rod that does not carry its weight, massless in
/// the flexible scene, gets it too: rapier holds a massless dynamic link immovable). A body the rod held beyond it (its URDF
/// child) is then held rigidly through the link's fixed joint, and a body a guide carried
/// (a `floating` joint's child) is fixed where it was. A rod's clamp on another link and a
/// free tip's dead load go with the element. The rods' lengths and sections are read from
/// the flexible scene as loaded (`rods`, `scene`).
pub fn rigid_twin(text: &str, rods: &Rods, scene: &UrdfScene) -> Result<String, String> {
    let mut out = text.to_owned();
    let tag = "rodchain:flexible";
    while let Some(at) = out.find(&format!("<{tag}")) {
        let end = element_end(&out, at, tag).ok_or("an unterminated rodchain:flexible")?;
        let link = attribute(&out, at, "link")
            .ok_or("a rodchain:flexible without `link`")?
            .to_owned();
        let carried = attribute(&out, at, "carried").map(str::to_owned);
        let carried = carried.or_else(|| {
            let body = &out[at..end];
            let key = "carried=\"";
            let s = body.find(key)? + key.len();
            Some(body[s..s + body[s..].find('"')?].to_owned())
        });
        out.replace_range(at..end, "");
        let desc = &scene
            .rods
            .get(&link)
            .and_then(|h| rods.get(*h))
            .ok_or_else(|| format!("no rod for link `{link}`"))?
            .desc;
        {
            let (rod, density) = (&desc.rod, desc.rod.material.density);
            let (l, s) = (rod.length, &rod.section);
            let mass = rod.mass_per_length() * l;
            let bend = mass * l * l / 12.0;
            let inertial = format!(
                "<inertial><origin xyz=\"0 0 {}\"/><mass value=\"{mass:e}\"/><inertia ixx=\"{:e}\" ixy=\"0\" ixz=\"0\" iyy=\"{:e}\" iyz=\"0\" izz=\"{:e}\"/></inertial>",
                l / 2.0,
                density * l * s.ixx + bend,
                density * l * s.iyy + bend,
                density * l * (s.ixx + s.iyy),
            );
            let open = format!("<link name=\"{link}\">");
            let empty = format!("<link name=\"{link}\"/>");
            if out.contains(&open) {
                out = out.replacen(&open, &format!("{open}\n    {inertial}"), 1);
            } else if out.contains(&empty) {
                out = out.replacen(&empty, &format!("{open}{inertial}</link>"), 1);
            } else {
                return Err(format!("no link `{link}` to give the rod's inertia"));
            }
        }
        if let Some(body) = carried {
            out = fix_floating(&out, &body);
        }
    }
    Ok(out)
}

/// `text` with the `floating` joint whose child is `link` made `fixed`.
fn fix_floating(text: &str, link: &str) -> String {
    let child = format!("<child link=\"{link}\"/>");
    let mut out = text.to_owned();
    let mut from = 0;
    while let Some(i) = out[from..].find("<joint ") {
        let at = from + i;
        let Some(end) = element_end(&out, at, "joint") else {
            break;
        };
        if out[at..end].contains(&child) && attribute(&out, at, "type") == Some("floating") {
            let fixed = out[at..end].replacen("type=\"floating\"", "type=\"fixed\"", 1);
            out.replace_range(at..end, &fixed);
            break;
        }
        from = end;
    }
    out
}

/// Loads `text` (named `file`) into a world at `dt`, `substeps` × `sweeps`, steps it for
/// `seconds` with the motors held at their initial targets (`Rods::step` when `flexible`,
/// the world's own step otherwise), no body allowed to sleep, and reads the settled figures.
pub fn settle(
    text: &str,
    file: &str,
    dt: f64,
    (substeps, sweeps): (usize, usize),
    seconds: f64,
    flexible: bool,
) -> Result<Settled, String> {
    let mut world = world_with(dt, substeps, sweeps);
    let mut rods = Rods::new();
    // the coupling at any dt, measured: the load-time refusal of a dt too large for a
    // rod-held body (`UrdfLoadOptions::check_time_step`) is off here
    let options = UrdfLoadOptions {
        check_time_step: false,
        ..UrdfLoadOptions::default()
    };
    let scene = load_str(text, file, &mut world, &mut rods, &options).map_err(|e| e.to_string())?;
    // rapier puts a rigid scene's bodies to sleep at rest, which skips their steps and
    // zeroes their motors' impulses: awake, both twins are stepped and read alike
    for (_, body) in world.bodies.iter_mut() {
        *body.activation_mut() = RigidBodyActivation::cannot_sleep();
    }
    let steps = (seconds / dt).round().max(1.0) as usize;
    let (mut failed, mut wall, mut last_dt) = (0, 0.0, dt);
    let mut used = (substeps, sweeps);
    for _ in 0..steps {
        let start = Instant::now();
        if flexible {
            let report = rods.step(&mut world);
            failed += report.failed;
            last_dt = report.substep_dt;
            used.0 = used.0.max(report.substeps * substeps);
            used.1 = used.1.max(report.sweeps);
        } else {
            world.step();
        }
        wall += start.elapsed().as_secs_f64();
    }
    let bounded = world.bodies.iter().all(|(_, b)| {
        let p = vector_to_na(b.translation());
        p.iter().all(|v| v.is_finite()) && p.norm() < 10.0
    });
    Ok(Settled {
        bounded,
        failed,
        used,
        motors: motor_error(&world, &rods, &scene, last_dt),
        hanging: hanging_force_error(&world, &rods),
        tip: shot_tip_error(&world, &rods),
        micros: wall / steps as f64 * 1e6,
    })
}
