//! `rodchain simulate ROBOT.urdf`: load a URDF robot with flexible links into a rapier
//! world, set motor targets (fixed, ramped, or from a `--trajectory` table), step it, print one record per printed step and a
//! summary of the run on stderr.
//!
//! A record (JSON line, or CSV row) holds `step` (1-based), `time` (s, after the step),
//! `substeps` (the world steps the step was divided into, see `Rods::step`),
//! `rapier_seconds` (wall time of those world steps), and for each rod (sorted by name) the
//! result of its last solve in the step, at the bodies' poses then:
//! - `status`: `converged`, or the solver's status word (`diverged`, `unreachable`, …) with
//!   its `message`; a rod that did not converge has no numbers in that record (the run
//!   goes on, and the rod keeps its last good state);
//! - `model` and `segments`: the element model and n in use;
//! - `effective_length` l (m; the base-to-guide length for a guide);
//! - `tip_position` (m, world); `tip_force` (N) and `tip_moment` (N·m, about the tip point):
//!   the wrench the tip's holder or load applies to the rod, world axes;
//! - `base_force`, `base_moment` (about the base point): the wrench the base applies to the
//!   rod, world axes;
//! - `end_position` (m, world): a guided rod's free end beyond the guide, else null;
//! - `iterations` (Newton) and `solve_seconds` (wall time);
//!
//! - with `--shape`, `shape`: `points` (the centreline at the element boundaries) and
//!   `rotations` (the material frames there, row-major, columns the section's x, y and the
//!   tangent), base first;
//! - with `--sections`, `sections` (as `rodchain solve`'s: `s`, `force` = \[V_x, V_y, N\],
//!   `moment` = \[M_x, M_y, T\] in each section's principal frame, `von_mises` with a section
//!   shape) and, with a section shape, `stress` (`max_von_mises` \[Pa\], `arc_length`,
//!   `point`, `normal`, `shear`, and `allowable_stress`, `utilisation` with an allowable
//!   stress);
//! - with `--contacts`, `contacts`: each contact of the rod with a collider, `link` (the
//!   URDF link whose collider it is, or null), `collider` (its index in the world's collider
//!   set), `arc_length` (m), `point` (where the rod touches, on the collider's surface),
//!   `normal` (out of the collider) and `force` (N, on the rod: normal plus friction; the
//!   collider's body gets its opposite);
//!
//! and for each motorised joint (sorted by name) its `position` (rad or m) and the `torque`
//! (N·m, revolute) or `force` (N, prismatic) its motor applied to the child link about
//! (along) the joint axis in the step's last substep (`UrdfScene::joint_motor_effort`).
//!
//! The summary names each rod whose utilisation (largest von Mises stress over its
//! `allowable_stress`) exceeded 1, in how many steps and when first; exceeding it does not
//! change the exit code, which is about the solves alone.
//!
//! Exit codes: 0 every rod's last solve converged; 4 some rod ended failed (or, with
//! `--fail-fast`, failed at all); 2 invalid input; 1 the records could not be written.

mod ramp;
mod record;
mod summary;
mod trajectory;

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::process::ExitCode;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfError, UrdfLoadOptions, UrdfScene};

use crate::args::{Format, SimulateArgs};
pub(crate) use ramp::{parse_ramp, Ramp};
use record::{csv_header, csv_row, record, Sources};
use summary::Summary;
use trajectory::{read_trajectory, Trajectory};

/// Why a run stopped early, or ended badly.
enum Failure {
    /// The URDF file, a `--target` or a `--ramp` is invalid.
    Input(UrdfError),
    /// The records could not be written.
    Output(std::io::Error),
    /// A rod ended failed (or failed at all, with `--fail-fast`).
    Rod,
    /// Options that do not go together.
    Usage(&'static str),
    /// The `--trajectory` file or the ramps are invalid (the message names the file and
    /// line, or the joint).
    Invalid(String),
}

/// The one mapping from failures to exit codes.
fn exit_code(failure: &Failure) -> u8 {
    match failure {
        Failure::Input(_) | Failure::Usage(_) | Failure::Invalid(_) => 2,
        Failure::Output(_) => 1,
        Failure::Rod => 4,
    }
}

/// Runs `rodchain simulate`.
pub(crate) fn run(args: &SimulateArgs) -> ExitCode {
    match simulate(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            match &failure {
                Failure::Input(error) => eprintln!("rodchain: invalid: {error}"),
                Failure::Output(error) => eprintln!("rodchain: cannot write the records: {error}"),
                Failure::Rod => {}
                Failure::Usage(message) => eprintln!("rodchain: invalid: {message}"),
                Failure::Invalid(message) => eprintln!("rodchain: invalid: {message}"),
            }
            ExitCode::from(exit_code(&failure))
        }
    }
}

/// Progress on stderr: a bar on a terminal, else a plain line every tenth of the run.
enum Progress {
    Off,
    Bar(ProgressBar),
    Lines { total: usize, start: Instant },
}

impl Progress {
    fn new(asked: bool, steps: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        if terminal && (asked || steps > 1000) {
            let bar = ProgressBar::new(steps as u64);
            if let Ok(style) =
                ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} ({eta} left)")
            {
                bar.set_style(style);
            }
            Progress::Bar(bar)
        } else if asked {
            Progress::Lines {
                total: steps,
                start: Instant::now(),
            }
        } else {
            Progress::Off
        }
    }

    fn step(&self, step: usize) {
        match self {
            Progress::Off => {}
            Progress::Bar(bar) => bar.inc(1),
            Progress::Lines { total, start } => {
                let tenth = (*total / 10).max(1);
                if step % tenth == 0 || step == *total {
                    let elapsed = start.elapsed().as_secs_f64();
                    let left = elapsed * (*total - step) as f64 / step as f64;
                    eprintln!(
                        "rodchain simulate: step {step}/{total} ({:.0} %), {elapsed:.1} s, about {left:.1} s left",
                        100.0 * step as f64 / *total as f64
                    );
                }
            }
        }
    }

    fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// The targets at time `t`: each ramp from its joint's starting target.
fn apply_ramps(
    ramps: &[(Ramp, f64)],
    scene: &UrdfScene,
    world: &mut PhysicsWorld,
    t: f64,
) -> Result<(), UrdfError> {
    for (ramp, from) in ramps {
        scene.set_joint_target(world, &ramp.joint, ramp.at(*from, t))?;
    }
    Ok(())
}

/// The targets of a trajectory at time `t`.
fn apply_trajectory(
    trajectory: Option<&Trajectory>,
    scene: &UrdfScene,
    world: &mut PhysicsWorld,
    t: f64,
) -> Result<(), UrdfError> {
    if let Some(trajectory) = trajectory {
        for (j, joint) in trajectory.joints.iter().enumerate() {
            scene.set_joint_target(world, joint, trajectory.at(j, t))?;
        }
    }
    Ok(())
}

/// Loads, sets the targets, steps and writes the records and the summary.
fn simulate(args: &SimulateArgs) -> Result<(), Failure> {
    if args.shape && args.format == Format::Csv {
        return Err(Failure::Usage(
            "--shape adds nested arrays to the records: use it with --format jsonl",
        ));
    }
    if args.contacts && args.format == Format::Csv {
        return Err(Failure::Usage(
            "--contacts adds nested arrays to the records: use it with --format jsonl",
        ));
    }
    if args.sections && args.format == Format::Csv {
        return Err(Failure::Usage(
            "--sections adds nested arrays to the records: use it with --format jsonl",
        ));
    }
    let twice = |(k, r): &(usize, &Ramp)| args.ramps[..*k].iter().any(|o| o.joint == r.joint);
    if let Some((_, r)) = args.ramps.iter().enumerate().find(twice) {
        return Err(Failure::Invalid(format!(
            "joint `{}` has two --ramp options: give one per joint (or a --trajectory table)",
            r.joint
        )));
    }
    let trajectory = args
        .trajectory
        .as_deref()
        .map(read_trajectory)
        .transpose()
        .map_err(Failure::Invalid)?;
    if let Some(t) = &trajectory {
        if let Some(joint) = t.joints.iter().find(|j| {
            args.ramps.iter().any(|r| &r.joint == *j) || args.targets.iter().any(|(n, _)| n == *j)
        }) {
            return Err(Failure::Invalid(format!(
                "joint `{joint}` has a --target or --ramp and a column in the --trajectory: give it one"
            )));
        }
    }
    let [gx, gy, gz] = args.gravity;
    let mut world = PhysicsWorld {
        gravity: Vector::new(gx as f32, gy as f32, gz as f32),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = args.dt as f32;
    world.integration_parameters.num_solver_iterations = args.substeps as usize;
    world.integration_parameters.num_internal_pgs_iterations = args.pgs as usize;
    let mut rods = Rods::new();
    let scene = load(
        &args.file,
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .map_err(Failure::Input)?;
    for (joint, target) in &args.targets {
        scene
            .set_joint_target(&mut world, joint, *target)
            .map_err(Failure::Input)?;
    }
    let ramps: Vec<(Ramp, f64)> = args
        .ramps
        .iter()
        .map(|r| {
            let from = scene
                .joint_target(&world, &r.joint)
                .map_err(Failure::Input)?;
            Ok((r.clone(), from))
        })
        .collect::<Result<_, Failure>>()?;
    // an unknown joint in the table fails here, before any record is written
    apply_trajectory(trajectory.as_ref(), &scene, &mut world, 0.0).map_err(Failure::Input)?;
    let mut out: Box<dyn Write> = match &args.output {
        Some(path) => {
            let file = File::create(path).map_err(|e| {
                let message = format!("cannot create `{}`: {e}", path.display());
                Failure::Output(std::io::Error::new(e.kind(), message))
            })?;
            Box::new(BufWriter::new(file))
        }
        None => Box::new(BufWriter::new(std::io::stdout().lock())),
    };
    let mut rod_names: Vec<String> = scene.rods.keys().cloned().collect();
    rod_names.sort_unstable();
    let motor_names = scene.motor_names();
    if args.format == Format::Csv {
        writeln!(out, "{}", csv_header(&rod_names, &motor_names, &scene))
            .map_err(Failure::Output)?;
    }
    let progress = Progress::new(args.progress, args.steps);
    let mut summary = Summary::new(&rod_names, &rods, args.sections);
    let every = args.every as usize;
    let start = Instant::now();
    let mut stopped = false;
    for step in 1..=args.steps {
        let t0 = (step - 1) as f64 * args.dt;
        apply_ramps(&ramps, &scene, &mut world, t0).map_err(Failure::Input)?;
        apply_trajectory(trajectory.as_ref(), &scene, &mut world, t0).map_err(Failure::Input)?;
        let report = rods.step(&mut world);
        progress.step(step);
        let failed = summary.add(step, step as f64 * args.dt, &report, &rods);
        stopped = failed && args.fail_fast;
        if step % every != 0 && step != args.steps && !stopped {
            continue;
        }
        let sources = Sources {
            rod_names: &rod_names,
            motor_names: &motor_names,
            rods: &rods,
            scene: &scene,
            world: &world,
            shape: args.shape,
            sections: args.sections,
            contacts: args.contacts,
        };
        let r = record(step, step as f64 * args.dt, &report, &sources);
        let line = match args.format {
            Format::Jsonl => serde_json::to_string(&r).map_err(|e| Failure::Output(e.into()))?,
            Format::Csv => csv_row(&r),
        };
        writeln!(out, "{line}").map_err(Failure::Output)?;
        if stopped {
            break;
        }
    }
    progress.finish();
    out.flush().map_err(Failure::Output)?;
    summary.finish(start.elapsed().as_secs_f64());
    eprint!("{summary}");
    if stopped {
        eprintln!("rodchain simulate: stopped at the first failed rod step (--fail-fast)");
    }
    if stopped || summary.ended_failed() {
        return Err(Failure::Rod);
    }
    Ok(())
}
