//! The paper's compliant parallel manipulator, loaded from `urdf/planar_manipulator.urdf` into a rapier world: the README's table over q1 (effective length against the fixed–guided closed form, guide force, actuator torque against virtual work) and an SVG of the deformed rods (`--q1 a,b,c`, `--plot FILE.svg`).

use std::path::Path;

use nalgebra::Vector3;
use plotters::prelude::*;
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};
use rodchain_reference as reference;

/// The crank radius r₀ and the guide's height h₀ above its clamp at q1 = 0 \[m\] (the file's
/// header comment); the rods' total length L₀.
const R0: f64 = 0.075;
const H0: f64 = 0.08;
const L0: f64 = 0.115;

struct Args {
    q1: Vec<f64>,
    plot: Option<String>,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        q1: (0..=4).map(|i| f64::from(i) * 0.2).collect(),
        plot: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--q1" => {
                let v = it
                    .next()
                    .ok_or("--q1 needs a comma-separated list of angles [rad]")?;
                args.q1 = v
                    .split(',')
                    .map(|s| {
                        s.trim()
                            .parse::<f64>()
                            .map_err(|e| format!("--q1: `{s}`: {e}"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--plot" => args.plot = Some(it.next().ok_or("--plot needs a file name")?),
            "-h" | "--help" => {
                return Err("usage: planar_manipulator [--q1 0,0.4,0.8] [--plot FILE.svg]".into())
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    Ok(args)
}

/// The paper's mechanism without gravity, at 32 substeps × 32 sweeps: the loop of impulse
/// joints is stiffer in rapier's iterative solve with more sweeps (`examples/solver_settings.rs`
/// measures how much).
fn scene() -> Result<(PhysicsWorld, Rods, UrdfScene), Box<dyn std::error::Error>> {
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 32;
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/planar_manipulator.urdf");
    let scene = load(&path, &mut world, &mut rods, &UrdfLoadOptions::default())?;
    Ok((world, rods, scene))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = parse()?;
    let (mut world, mut rods, scene) = scene()?;
    let mut shapes: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut trajectory = Vec::new();
    let (mut worst_length, mut worst_torque) = (0.0_f64, 0.0_f64);
    println!("| q1 (rad) | l, rapier (mm) | l, closed form (mm) | error (µm) | guide force (N) | actuator torque (N·m) | virtual work (N·m) | relative difference |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    for &target in &args.q1 {
        scene.set_joint_target(&mut world, "q1", target)?;
        for _ in 0..180 {
            rods.step(&mut world);
        }
        let q1 = scene.joint_position(&world, "q1").ok_or("no q1")?;
        let torque = scene
            .joint_motor_torque(&world, "q1")
            .ok_or("no q1 torque")?;
        let left = rods
            .by_name("rod_left")
            .and_then(|l| l.solution())
            .ok_or("rod_left did not converge")?;
        // the guide point relative to its clamp, as the file's header derives it
        let (x, z) = (R0 * q1.sin(), H0 - R0 * (1.0 - q1.cos()));
        let ei = left.chain.rod.bending_stiffness_y();
        let closed_form = if x > 1e-12 {
            reference::guided::fixed_guided_through(ei, x, z)
                .map_or(f64::NAN, |g| g.effective_length)
        } else {
            z
        };
        // virtual work: the motor holds Σ f·∂p/∂q1 of the guides' forces on the rods, the
        // platform translating with ∂p/∂q1 = r₀ (cos q1, 0, −sin q1)
        let dp = Vector3::new(R0 * q1.cos(), 0.0, -R0 * q1.sin());
        let virtual_work: f64 = ["rod_left", "rod_right"]
            .iter()
            .filter_map(|n| rods.by_name(n).and_then(|l| l.solution()))
            .map(|s| s.tip_wrench.force.dot(&dp))
            .sum();
        worst_length = worst_length.max((left.state.length - closed_form).abs());
        let relative = if virtual_work.abs() > 1e-6 {
            worst_torque = worst_torque.max((torque - virtual_work).abs() / virtual_work.abs());
            format!("{:.1e}", (torque - virtual_work).abs() / virtual_work.abs())
        } else {
            "—".into()
        };
        println!(
            "| {:.4} | {:.4} | {:.4} | {:.2} | {:.3} | {:.4} | {:.4} | {relative} |",
            unsigned_zero(q1, 5e-5),
            1e3 * left.state.length,
            1e3 * closed_form,
            1e6 * (left.state.length - closed_form).abs(),
            unsigned_zero(left.tip_wrench.force.x, 5e-4),
            unsigned_zero(torque, 5e-5),
            unsigned_zero(virtual_work, 5e-5),
        );
        let mut pts: Vec<(f64, f64)> = left.shape.iter().map(|p| (p.x, p.z)).collect();
        if let Some(end) = left.end {
            pts.push((end.translation.x, end.translation.z));
            trajectory.push((end.translation.x, end.translation.z));
        }
        shapes.push(pts);
    }
    println!(
        "\nLargest |l − closed form|: {worst_length:.1e} m; largest relative difference of \
         the motor torque from the virtual work: {worst_torque:.1e}."
    );
    if let Some(file) = args.plot {
        plot(&file, &shapes, &trajectory)?;
        eprintln!("wrote {file}");
    }
    Ok(())
}

/// The deformed left rod at each q1, the end effector's path and the guide's circle.
fn plot(
    file: &str,
    shapes: &[Vec<(f64, f64)>],
    trajectory: &[(f64, f64)],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(file, (640, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Deformed rods and end-effector path (CZ18 Fig. 8)",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(-0.01..0.08, -0.005..(L0 + 0.01))?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("z (m)")
        .draw()?;
    for (i, pts) in shapes.iter().enumerate() {
        let c = Palette99::pick(i).to_rgba();
        chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
    }
    chart
        .draw_series(LineSeries::new(
            trajectory.iter().copied(),
            BLACK.stroke_width(1),
        ))?
        .label("end-effector")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK));
    chart.draw_series(
        trajectory
            .iter()
            .map(|p| Circle::new(*p, 3, BLACK.filled())),
    )?;
    let circle: Vec<(f64, f64)> = (0..=40)
        .map(|i| f64::from(i) / 40.0 * 0.8)
        .map(|q: f64| (R0 * q.sin(), H0 - R0 * (1.0 - q.cos())))
        .collect();
    chart
        .draw_series(LineSeries::new(circle, BLUE.stroke_width(1)))?
        .label("guide path (r0 = 0.075 m)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLUE));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE)
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// `x`, or 0 where it would print as a signed zero at the table's precision (`below`).
fn unsigned_zero(x: f64, below: f64) -> f64 {
    if x.abs() < below {
        0.0
    } else {
        x
    }
}
