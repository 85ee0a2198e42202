//! Loads `urdf/glass_fiber_rig.urdf` (the paper's rig: a six-axis arm holding the tip of a 950 mm glass-fibre rod through a force/torque sensor), drives the tip along a path of spatial poses by inverse kinematics, prints the sensor's reading and the joint torques every step, and checks the settled state.
//!
//! `cargo run --release --example glass_fiber_rig` prints one JSON line per step (time, the
//! joints' coordinates and motor torques, the sensor's force and moment in its frame, the
//! rod's Newton iterations), then the settled checks at the last pose as Markdown tables.
//! Options:
//! `--steps N` (default: the path and 4 s of hold), `--every N` (print every N-th step),
//! `--plot FILE.svg` (the deformed rod at each pose, with the arm, in 3-D projection),
//! `--targets` (the motor targets of each pose, for the file and for `rodchain simulate
//! --ramp`, then exit), `--other-wrist` (P3 with the wrist's other solution, which leaves the
//! rod on another equilibrium at the same pose), `--summary` (no step lines: only the
//! settled checks, the tables of `docs/scenes.md`), `--hz N`, `--sweeps N`.

#[path = "scenes/draw.rs"]
mod draw;
#[path = "scenes/rig.rs"]
mod rig;
#[path = "scenes/rig_checks.rs"]
mod rig_checks;
#[path = "scenes/serial_arm.rs"]
mod serial_arm;
#[path = "scenes/shooting.rs"]
mod shooting;

use nalgebra::{Point3, Vector3};
use rig::{Rig, AVERAGE_SECONDS, HOLD_SECONDS, JOINTS, LEG_SECONDS};

struct Args {
    steps: Option<usize>,
    every: usize,
    plot: Option<String>,
    targets: bool,
    sweeps: usize,
    dt: f64,
    other_wrist: bool,
    summary: bool,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        steps: None,
        every: 1,
        plot: None,
        targets: false,
        sweeps: 8,
        dt: 1.0 / 60.0,
        other_wrist: false,
        summary: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut number = |what: &str| -> Result<usize, String> {
            let v = it.next().ok_or(format!("{what} needs a number"))?;
            v.parse().map_err(|e| format!("{what}: `{v}`: {e}"))
        };
        match a.as_str() {
            "--steps" => args.steps = Some(number("--steps")?),
            "--every" => args.every = number("--every")?.max(1),
            "--plot" => args.plot = Some(it.next().ok_or("--plot needs a file name")?),
            "--targets" => args.targets = true,
            "--other-wrist" => args.other_wrist = true,
            "--summary" => args.summary = true,
            "--sweeps" => args.sweeps = number("--sweeps")?,
            "--hz" => args.dt = 1.0 / number("--hz")? as f64,
            "-h" | "--help" => {
                return Err(
                    "usage: glass_fiber_rig [--steps N] [--every N] [--hz 60] [--sweeps 8] [--plot FILE.svg] [--targets] [--other-wrist] [--summary]"
                        .into(),
                )
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    Ok(args)
}

fn list(v: &[f64], digits: usize) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.digits$}")).collect();
    format!("[{}]", items.join(", "))
}

/// The motor targets of every waypoint (the joint coordinates and the feed-forward with the
/// links' weights and the rod's reaction there), and the `rodchain simulate` command that
/// ramps the motors from the file's targets to P3's.
fn print_targets(rig: &mut Rig) -> Result<(), Box<dyn std::error::Error>> {
    let waypoints = rig.waypoints()?;
    let dt = f64::from(rig.world.integration_parameters.dt);
    let mut t = 0.0;
    for (i, q) in waypoints.iter().enumerate() {
        // along the path to the waypoint, then 1 s there, so that the rod's reaction in the
        // feed-forward is the waypoint's
        while t < i as f64 * LEG_SECONDS {
            t += dt;
            rig.step_to(&Rig::path(&waypoints, t))?;
        }
        for _ in 0..(1.0 / dt) as usize {
            rig.step_to(q)?;
        }
        let targets = rig.targets_for(q);
        println!("P{i}: joints {} targets {}", list(q, 6), list(&targets, 6));
        if i == 3 {
            let ramps: Vec<String> = JOINTS
                .iter()
                .zip(&targets)
                .map(|(j, v)| format!("--ramp {j}={v:.6}@{:.1}", 3.0 * LEG_SECONDS))
                .collect();
            println!("rodchain simulate {} {}", rig::FILE, ramps.join(" "));
        }
    }
    Ok(())
}

/// The rod's centreline and the arm at each snapshot, the stand, in 3-D projection.
fn figure(
    file: &str,
    rig: &Rig,
    shapes: &[Vec<Point3<f64>>],
    arms: &[Vec<Point3<f64>>],
) -> Result<(), Box<dyn std::error::Error>> {
    let base = rig.world_from_base.translation.vector;
    let mut lines = vec![draw::Line::new(
        vec![Point3::new(base.x, base.y, 0.0), Point3::from(base)],
        plotters::prelude::BLACK,
        4,
    )
    .labelled("stand")];
    let names = [
        "P0: loaded, a planar bend",
        "P1: bent both ways",
        "P2: twisted by 0.7 rad",
        "P3: the paper's pose",
    ];
    for (i, (shape, arm)) in shapes.iter().zip(arms).enumerate() {
        let c = draw::snapshot_color(i);
        // P2's rod lies almost on P1's: P1 is drawn wider, under it
        let width = if i == 1 { 6 } else { 3 };
        lines.push(draw::Line::new(arm.clone(), c, 1));
        lines.push(
            draw::Line::new(shape.clone(), c, width).labelled(names.get(i).copied().unwrap_or("")),
        );
    }
    let view = draw::View {
        x: -0.2..1.3,
        y: -0.9..0.4,
        z: 0.0..1.3,
        yaw: -0.7,
        pitch: 0.4,
    };
    draw::figure(
        file,
        "The glass-fibre rig: rod and arm at each pose of the path",
        &view,
        &lines,
    )
}

/// A vector as `(x, y, z)` with `digits` decimals.
fn triple(v: &Vector3<f64>, digits: usize) -> String {
    format!("({:.digits$}, {:.digits$}, {:.digits$})", v.x, v.y, v.z)
}

/// The settled state against `solve`, shooting, the paper's wrench, statics and virtual
/// work, as Markdown tables.
fn settled_checks(rig: &Rig, mean_torque: &[f64]) -> Result<(), Box<dyn std::error::Error>> {
    use rig_checks::relative;
    let link = rig.rod();
    let rod = link.desc.rod;
    let params = &rig.world.integration_parameters;
    println!(
        "Settled at the last pose ({:.0} Hz, {} substeps × {} sweeps; the rod {}, n = {}, {:.1} g):\n",
        1.0 / f64::from(params.dt),
        params.num_solver_iterations,
        params.num_internal_pgs_iterations,
        link.model.name(),
        link.segments,
        1e3 * rod.mass_per_length() * rod.length
    );
    let all = rig_checks::tip_wrenches(rig, true)?;
    println!("| the flange's wrench on the rod (world axes, about the tip) | m (N·m) | f (N) | relative difference from the scene (\\|Δm\\|/\\|m\\| + \\|Δf\\|/\\|f\\|) |");
    println!("|---|---|---|---:|");
    for (i, w) in all.iter().enumerate() {
        let difference = relative(&w.wrench, &all[0].wrench);
        println!(
            "| {} | {} | {} | {} |",
            w.name,
            triple(&w.wrench.moment, 5),
            triple(&w.wrench.force, 4),
            if i == 0 {
                "—".into()
            } else {
                format!("{difference:.1e}")
            }
        );
    }
    if let [scene, _, fine, reissner, kirchhoff, ..] = all.as_slice() {
        let (a, b) = (&scene.wrench, &fine.wrench);
        let richardson = rodchain::math::Wrench::new(
            b.moment + (b.moment - a.moment) / 3.0,
            b.force + (b.force - a.force) / 3.0,
        );
        println!("\n| against Reissner's extensible rod | relative difference |\n|---|---:|");
        for (name, w) in [
            (scene.name.as_str(), a),
            ("the Richardson pair (n, 2n)", &richardson),
            ("Kirchhoff's inextensible rod", &kirchhoff.wrench),
        ] {
            println!("| {name} | {:.1e} |", relative(w, &reissner.wrench));
        }
    }
    println!("\n| the load problem: the tip under the sensor's wrench and the rod's weight | position (m) | tangent | \\|Δp\\|/L + angle from rapier's |");
    println!("|---|---|---|---:|");
    let poses = rig_checks::tip_poses(rig)?;
    for (i, p) in poses.iter().enumerate() {
        let r = p.pose.rotation.to_rotation_matrix();
        let distance = rig_checks::pose_distance(&p.pose, &poses[0].pose, rod.length);
        println!(
            "| {} | {} | {} | {} |",
            p.name,
            triple(&p.pose.translation.vector, 6),
            triple(&r.matrix().column(2).into_owned(), 6),
            if i == 0 {
                "—".into()
            } else {
                format!("{distance:.1e}")
            }
        );
    }
    let axes = rig.world_from_base.rotation.inverse();
    let (mp, fp) = rig::PAPER_PREDICTED;
    let (mm, fm) = rig::PAPER_MEASURED;
    let predicted = rodchain::math::Wrench::new(mp.into(), fp.into());
    let mut rows: Vec<(String, rodchain::math::Wrench)> = rig_checks::tip_wrenches(rig, false)?
        .into_iter()
        .map(|w| {
            let local = rodchain::math::Wrench::new(axes * w.wrench.moment, axes * w.wrench.force);
            (w.name, local)
        })
        .collect();
    let weightless = rows.first().map(|r| r.1);
    let mut weight_effect = String::new();
    if let (Some(with), Some(without)) = (all.get(1), weightless) {
        let local =
            rodchain::math::Wrench::new(axes * with.wrench.moment, axes * with.wrench.force);
        rows.push((format!("{}, with the rod's weight", with.name), local));
        let part = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm() / b.norm();
        weight_effect = format!(
            "\nThe rod's weight changes the chain's wrench by {:.1e} in moment and {:.1e} in force (\\|Δm\\|/\\|m\\|, \\|Δf\\|/\\|f\\|).",
            part(&local.moment, &without.moment),
            part(&local.force, &without.force)
        );
    }
    rows.push(("the paper's prediction F_p (eq. 23)".into(), predicted));
    rows.push((
        "the paper's measurement F_m (eq. 23)".into(),
        rodchain::math::Wrench::new(mm.into(), fm.into()),
    ));
    println!("\n| without the rod's weight (the rod's base axes) | m (N·m) | f (N) | \\|Δm\\|/\\|m_p\\| | \\|Δf\\|/\\|f_p\\| |");
    println!("|---|---|---|---:|---:|");
    for (name, w) in &rows {
        println!(
            "| {name} | {} | {} | {:.1e} | {:.1e} |",
            triple(&w.moment, 4),
            triple(&w.force, 4),
            (w.moment - predicted.moment).norm() / predicted.moment.norm(),
            (w.force - predicted.force).norm() / predicted.force.norm()
        );
    }
    println!("{weight_effect}");
    println!("\n| joint | motor, mean of the last {AVERAGE_SECONDS} s (N·m) | statics (N·m) | virtual work −Jᵀ·W (N·m) | (motor − Jᵀ·W) / Jᵀ·W |");
    println!("|---|---:|---:|---:|---:|");
    for t in rig_checks::joint_torques(rig, mean_torque)? {
        println!(
            "| {} | {:.5} | {:.5} | {:.5} | {:.1e} |",
            t.joint,
            t.motor,
            t.statics,
            t.virtual_work,
            (t.motor - t.virtual_work) / t.virtual_work
        );
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = parse()?;
    let mut rig = Rig::load(args.dt, args.sweeps)?;
    if args.targets {
        print_targets(&mut rig)?;
        return Ok(());
    }
    let dt = f64::from(rig.world.integration_parameters.dt);
    let waypoints = rig.waypoints_with(args.other_wrist)?;
    let steps = args
        .steps
        .unwrap_or(((3.0 * LEG_SECONDS + HOLD_SECONDS) / dt).round() as usize);
    let mut failed = 0;
    let last_second = (AVERAGE_SECONDS / dt).round() as usize;
    let mut mean_torque = [0.0; 6];
    let mut shapes: Vec<Vec<Point3<f64>>> = Vec::new();
    let mut arms: Vec<Vec<Point3<f64>>> = Vec::new();
    for step in 1..=steps {
        let t = step as f64 * dt;
        let report = rig.step_to(&Rig::path(&waypoints, t))?;
        failed += report.failed;
        if report.failed > 0 {
            eprintln!(
                "step {step}: the rod failed: {:?}",
                rig.rod().last_error.as_ref().map(|e| e.to_string())
            );
        }
        // snapshots at the end of each leg and at the end
        let at_pose = (1..=3).any(|leg| (t - leg as f64 * LEG_SECONDS).abs() < 0.5 * dt);
        if at_pose || step == 1 {
            if let Some(s) = rig.rod().solution() {
                shapes.push(s.shape.clone());
                arms.push(rig.arm_polyline());
            }
        }
        let tau = rig.motor_torques(&report);
        if step + last_second > steps {
            for (m, t) in mean_torque.iter_mut().zip(&tau) {
                *m += t / last_second as f64;
            }
        }
        if args.summary || (step % args.every != 0 && step != steps) {
            continue;
        }
        let q = rig.joint_positions();
        let (f, m) = rig.sensor().map_or(
            (Vector3::repeat(f64::NAN), Vector3::repeat(f64::NAN)),
            |w| (w.force, w.moment),
        );
        println!(
            "{{\"step\": {step}, \"time\": {t:.4}, \"q\": {}, \"torque\": {}, \"sensor_force\": {}, \"sensor_moment\": {}, \"iterations\": {}, \"failed\": {}}}",
            list(q.as_slice(), 6),
            list(&tau, 4),
            list(f.as_slice(), 5),
            list(m.as_slice(), 5),
            report.max_iterations,
            report.failed
        );
    }
    eprintln!("{steps} steps, {failed} failed rod steps");
    settled_checks(&rig, &mean_torque)?;
    if let Some(file) = args.plot {
        figure(&file, &rig, &shapes, &arms)?;
        eprintln!("wrote {file}");
    }
    Ok(())
}
