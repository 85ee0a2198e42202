//! `rodchain simulate ROBOT.urdf`: load a URDF robot with flexible links into a rapier
//! world, set motor targets, step it and print one record per printed step.
//!
//! A record (JSON line, or CSV row) holds `step` (1-based), `time` (s, after the step), and
//! for each rod (sorted by name) the result of the solve made at the start of the step, at
//! the bodies' poses then:
//! - `status`: `converged`, or the solver's status word (`diverged`, `unreachable`, …) with
//!   its `message`; a rod that did not converge has no numbers in that record (the run
//!   goes on, and the rod keeps its last good state);
//! - `effective_length` l (m; the base-to-guide length for a guide);
//! - `tip_position` (m, world); `tip_force` (N) and `tip_moment` (N·m, about the tip point):
//!   the wrench the tip's holder or load applies to the rod, world axes;
//! - `base_force`, `base_moment` (about the base point): the wrench the base applies to the
//!   rod, world axes;
//! - `end_position` (m, world): a guided rod's free end beyond the guide, else null;
//! - `iterations` (Newton) and `solve_seconds` (wall time).
//!
//! and for each motorised joint (sorted by name) its `position` (rad or m) and `torque`
//! (N·m or N) after the step: what the motor applied to the child link about (along) the
//! joint axis.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::{RodLink, Rods};
use rodchain::urdf::{load, UrdfError, UrdfLoadOptions, UrdfScene};
use serde::Serialize;

use crate::args::{Format, SimulateArgs};

/// Why a run stopped early.
enum Failure {
    /// The URDF file or a `--target` is invalid.
    Input(UrdfError),
    /// The records could not be written.
    Output(std::io::Error),
}

/// The one mapping from failures to exit codes.
fn exit_code(failure: &Failure) -> u8 {
    match failure {
        Failure::Input(_) => 2,
        Failure::Output(_) => 1,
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
            }
            ExitCode::from(exit_code(&failure))
        }
    }
}

/// One rod in one record.
#[derive(Serialize)]
struct RodRecord<'a> {
    name: &'a str,
    status: &'static str,
    message: Option<String>,
    effective_length: Option<f64>,
    tip_position: Option<[f64; 3]>,
    tip_force: Option<[f64; 3]>,
    tip_moment: Option<[f64; 3]>,
    base_force: Option<[f64; 3]>,
    base_moment: Option<[f64; 3]>,
    end_position: Option<[f64; 3]>,
    iterations: Option<usize>,
    solve_seconds: f64,
}

/// One motorised joint in one record.
#[derive(Serialize)]
struct JointRecord<'a> {
    name: &'a str,
    position: Option<f64>,
    torque: Option<f64>,
}

/// One printed step.
#[derive(Serialize)]
struct Record<'a> {
    step: usize,
    time: f64,
    rods: Vec<RodRecord<'a>>,
    joints: Vec<JointRecord<'a>>,
}

fn array(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn rod_record<'a>(name: &'a str, link: &RodLink) -> RodRecord<'a> {
    let mut record = RodRecord {
        name,
        status: "converged",
        message: None,
        effective_length: None,
        tip_position: None,
        tip_force: None,
        tip_moment: None,
        base_force: None,
        base_moment: None,
        end_position: None,
        iterations: None,
        solve_seconds: link.solve_seconds,
    };
    match (&link.solution, &link.last_error) {
        (_, Some(error)) => {
            record.status = error.status();
            record.message = Some(error.to_string());
        }
        (_, None) if link.failures > 0 => {
            record.status = "not solved";
            record.message = Some("a body the rod is attached to is no longer in the world".into());
        }
        (None, None) => {
            record.status = "not solved";
            record.message = Some("the rod has not been solved yet".into());
        }
        (Some(s), None) => {
            record.effective_length = Some(s.state.length);
            record.tip_position = Some(array(&s.tip.translation.vector));
            record.tip_force = Some(array(&s.tip_wrench.force));
            record.tip_moment = Some(array(&s.tip_wrench.moment));
            record.base_force = Some(array(&s.base_wrench.force));
            record.base_moment = Some(array(&s.base_wrench.moment));
            record.end_position = s.end.map(|e| array(&e.translation.vector));
            record.iterations = Some(s.report.iterations);
        }
    }
    record
}

fn record<'a>(
    step: usize,
    time: f64,
    rod_names: &'a [String],
    motor_names: &[&'a str],
    rods: &Rods,
    scene: &UrdfScene,
    world: &PhysicsWorld,
) -> Record<'a> {
    Record {
        step,
        time,
        rods: rod_names
            .iter()
            .filter_map(|n| rods.by_name(n).map(|link| rod_record(n, link)))
            .collect(),
        joints: motor_names
            .iter()
            .map(|n| JointRecord {
                name: n,
                position: scene.joint_position(world, n),
                torque: scene.joint_motor_torque(world, n),
            })
            .collect(),
    }
}

/// The CSV header of the records' columns.
fn csv_header(rod_names: &[String], motor_names: &[&str]) -> String {
    let mut columns = vec!["step".to_string(), "time".to_string()];
    for n in rod_names {
        columns.push(format!("{n}.status"));
        columns.push(format!("{n}.message"));
        columns.push(format!("{n}.effective_length"));
        for group in [
            "tip",
            "tip_force",
            "tip_moment",
            "base_force",
            "base_moment",
            "end",
        ] {
            for axis in ["x", "y", "z"] {
                columns.push(format!("{n}.{group}_{axis}"));
            }
        }
        columns.push(format!("{n}.iterations"));
        columns.push(format!("{n}.solve_seconds"));
    }
    for n in motor_names {
        columns.push(format!("{n}.position"));
        columns.push(format!("{n}.torque"));
    }
    columns.join(",")
}

/// A number for a CSV cell: plain decimals for moderate magnitudes, else scientific
/// notation (Rust's `{}` never uses an exponent, so 1e-30 would print 30 zeros).
fn csv_number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e9).contains(&a) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// A record as one CSV row (empty cells for missing values; the message quoted).
fn csv_row(r: &Record<'_>) -> String {
    let number = |v: Option<f64>| v.map(csv_number).unwrap_or_default();
    let mut cells = vec![r.step.to_string(), csv_number(r.time)];
    for rod in &r.rods {
        cells.push(rod.status.to_string());
        cells.push(
            rod.message
                .as_ref()
                .map(|m| format!("\"{}\"", m.replace('"', "\"\"")))
                .unwrap_or_default(),
        );
        cells.push(number(rod.effective_length));
        for v in [
            rod.tip_position,
            rod.tip_force,
            rod.tip_moment,
            rod.base_force,
            rod.base_moment,
            rod.end_position,
        ] {
            for i in 0..3 {
                cells.push(number(v.map(|a| a[i])));
            }
        }
        cells.push(rod.iterations.map(|n| n.to_string()).unwrap_or_default());
        cells.push(csv_number(rod.solve_seconds));
    }
    for j in &r.joints {
        cells.push(number(j.position));
        cells.push(number(j.torque));
    }
    cells.join(",")
}

/// Loads, sets the targets, steps and writes the records.
fn simulate(args: &SimulateArgs) -> Result<(), Failure> {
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
        writeln!(out, "{}", csv_header(&rod_names, &motor_names)).map_err(Failure::Output)?;
    }
    let show = args.progress || (std::io::stderr().is_terminal() && args.steps > 1000);
    let bar = if show {
        ProgressBar::new(args.steps as u64)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} ({eta} left)")
    {
        bar.set_style(style);
    }
    let every = args.every as usize;
    for step in 1..=args.steps {
        rods.step(&mut world);
        bar.inc(1);
        if step % every != 0 && step != args.steps {
            continue;
        }
        let r = record(
            step,
            step as f64 * args.dt,
            &rod_names,
            &motor_names,
            &rods,
            &scene,
            &world,
        );
        let line = match args.format {
            Format::Jsonl => serde_json::to_string(&r).map_err(|e| Failure::Output(e.into()))?,
            Format::Csv => csv_row(&r),
        };
        writeln!(out, "{line}").map_err(Failure::Output)?;
    }
    bar.finish_and_clear();
    out.flush().map_err(Failure::Output)
}
