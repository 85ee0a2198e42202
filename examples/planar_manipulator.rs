//! The paper's compliant parallel manipulator in a rapier world: one JSON line per q1, and an SVG of the deformed rods (`--q1 a,b,c`, `--plot FILE.svg`).

#[path = "../tests/common/manipulator.rs"]
mod manipulator;

use rodchain_reference as reference;

use std::time::Instant;

use manipulator::{build, H0, L0, R0};
use nalgebra::Vector3;
use plotters::prelude::*;

struct Args {
    q1: Vec<f64>,
    plot: Option<String>,
    segments: usize,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        q1: (0..=8).map(|i| f64::from(i) * 0.1).collect(),
        plot: None,
        segments: 50,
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
            "--segments" => {
                let v = it.next().ok_or("--segments needs a number")?;
                args.segments = v.parse().map_err(|e| format!("--segments: `{v}`: {e}"))?;
            }
            "-h" | "--help" => {
                return Err(
                    "usage: planar_manipulator [--q1 0,0.4,0.8] [--plot FILE.svg] [--segments 50]"
                        .into(),
                )
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    Ok(args)
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("[{:.9},{:.9},{:.9}]", v.x, v.y, v.z)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = parse()?;
    let mut m = build(args.segments);
    let mut shapes: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut trajectory = Vec::new();
    for &target in &args.q1 {
        m.set_q1(target);
        let start = Instant::now();
        let steps = m.settle(900);
        let step_seconds = start.elapsed().as_secs_f64() / steps as f64;
        let link = m.rods.get(m.rod_handles[0]).ok_or("rod missing")?;
        let s = link.solution.as_ref().ok_or("the rod has not converged")?;
        let ee = m.end_effector();
        let q1 = m.q1();
        let (x, z) = (R0 * q1.sin(), H0 - R0 * (1.0 - q1.cos()));
        let closed_form = if x > 1e-12 {
            reference::guided::fixed_guided_through(manipulator::rod().bending_stiffness_y(), x, z)
                .map(|g| g.effective_length)
                .unwrap_or(f64::NAN)
        } else {
            z
        };
        println!(
            "{{\"q1\":{:.9},\"effective_length\":{:.9},\"closed_form_length\":{closed_form:.9},\"end_effector\":{},\"guide_force\":{},\"guide_moment\":{},\"actuator_torque\":{:.9},\"step_seconds\":{:.3e},\"steps\":{steps}}}",
            q1,
            s.state.length,
            vec3(&ee),
            vec3(&s.tip_wrench.force),
            vec3(&s.tip_wrench.moment),
            m.actuator_torque(),
            step_seconds
        );
        let y0 = manipulator::RODS[0].1;
        let mut pts: Vec<(f64, f64)> = s.shape.iter().map(|p| (p.x, p.z)).collect();
        if let Some(end) = s.end {
            pts.push((end.translation.x, end.translation.z));
        }
        let _ = y0;
        shapes.push(pts);
        trajectory.push((ee.x, ee.z));
    }
    if let Some(file) = args.plot {
        let root = SVGBackend::new(&file, (640, 720)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Deformed rods and end-effector path (CZ18 Fig. 8)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(-0.01..0.08, -0.005..(H0 + L0 - H0 + 0.01))?;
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
        eprintln!("wrote {file}");
    }
    Ok(())
}
