//! The peak stresses of the paper's two glass-fibre scenes along their paths: the compliant
//! parallel manipulator (`urdf/planar_manipulator.urdf`, q1 driven 0 → 0.8 rad in the steps
//! of the `planar_manipulator` example, beside the fixed–guided closed form's stress at the
//! q1 reached) and the experiment rig (`urdf/glass_fiber_rig.urdf`,
//! the `glass_fiber_rig` example's path P0 → P3 and its hold). Each step, every rod's
//! largest von Mises stress over its sections and recovery points (`RodLink::stress`: the
//! rods are solid circles of r = 1 mm, from their `<cylinder>`), against a typical allowable
//! stress of glass fibre.
//!
//! `cargo run --release --example peak_stress` prints one Markdown table; `-- --plot
//! FILE.svg` also draws both scenes' rods at each pose of their paths coloured by their
//! utilisation against that allowable (on a log scale, with its colour bar).

#[path = "scenes/rig.rs"]
mod rig;
#[path = "scenes/serial_arm.rs"]
mod serial_arm;
#[path = "scenes/shipped.rs"]
mod shipped;

use rig::{Rig, HOLD_SECONDS, LEG_SECONDS};
use rodchain::rapier::RodLink;
use rodchain_reference as reference;

/// The manipulator's crank radius and guide height at q1 = 0 \[m\] (`planar_manipulator`).
const R0: f64 = 0.075;
const H0: f64 = 0.08;

/// A typical allowable stress of a pultruded glass-fibre rod \[Pa\]: about a third of its
/// ~1 GPa flexural strength, a common design margin for fatigue. Typical, not the paper's
/// (CZ18 gives no strength).
const TYPICAL_ALLOWABLE: f64 = 300e6;

/// The largest stress of one rod over a run: σ_vM \[Pa\], s \[m\], the arc length's
/// fraction of l, and what the path was at.
#[derive(Default)]
struct Peak {
    von_mises: f64,
    arc_length: f64,
    fraction: f64,
    at: String,
}

impl Peak {
    fn add(&mut self, link: &RodLink, at: impl FnOnce() -> String) {
        let (Some(peak), Some(l)) = (link.stress(), link.effective_length()) else {
            return;
        };
        if peak.stress.von_mises > self.von_mises {
            *self = Peak {
                von_mises: peak.stress.von_mises,
                arc_length: peak.arc_length,
                fraction: peak.arc_length / l,
                at: at(),
            };
        }
    }
}

fn row(scene: &str, rod: &str, p: &Peak, closed_form: Option<f64>) {
    println!(
        "| {scene} | {rod} | {:.1} | {} | {:.4} ({:.2} l) | {} | {:.2} |",
        p.von_mises * 1e-6,
        closed_form.map_or("—".into(), |c| format!("{:.1}", c * 1e-6)),
        p.arc_length,
        p.fraction,
        p.at,
        p.von_mises / TYPICAL_ALLOWABLE
    );
}

/// The manipulator: q1 to 0.2, 0.4, …, 0.8 rad, 180 steps each (no gravity, as the
/// example); per target, the peak over both rods in its 180 steps, and the fixed–guided
/// closed form's |M| r/I at the q1 reached (its moment at both ends, the largest).
fn manipulator(snapshots: &mut Vec<Snapshot>) -> Result<(), Box<dyn std::error::Error>> {
    let (mut world, mut rods, scene) = shipped::load_shipped("planar_manipulator.urdf", 32, 32);
    world.gravity = rapier3d::prelude::Vector::ZERO;
    let mut failed = 0;
    for target in (1..=4).map(|i| f64::from(i) * 0.2) {
        scene.set_joint_target(&mut world, "q1", target)?;
        let mut peak = Peak::default();
        let mut which = "";
        for _ in 0..180 {
            failed += rods.step(&mut world).failed;
            let q1 = scene.joint_position(&world, "q1").unwrap_or(f64::NAN);
            for name in ["rod_left", "rod_right"] {
                if let Some(link) = rods.by_name(name) {
                    let before = peak.von_mises;
                    peak.add(link, || format!("q1 = {q1:.4} rad"));
                    if peak.von_mises > before {
                        which = name;
                    }
                }
            }
        }
        let q1 = scene.joint_position(&world, "q1").ok_or("no q1")?;
        let link = rods.by_name("rod_left").ok_or("no rod_left")?;
        let rod = link.desc.rod;
        let (x, z) = (R0 * q1.sin(), H0 - R0 * (1.0 - q1.cos()));
        let exact = reference::guided::fixed_guided_through(rod.bending_stiffness_y(), x, z)?;
        let radius = 2.0 * (rod.section.iyy / rod.section.area).sqrt();
        let closed = exact.moment.abs() * radius / rod.section.iyy;
        for name in ["rod_left", "rod_right"] {
            snapshots.extend(rods.by_name(name).and_then(snapshot));
        }
        row(
            &format!("planar manipulator, q1 → {target:.1} rad"),
            which,
            &peak,
            Some(closed),
        );
    }
    eprintln!("manipulator: 720 steps, {failed} failed rod steps");
    Ok(())
}

/// The rig: the path P0 → P3 (three legs) and the hold, at 60 Hz; the peak of each.
fn rig(snapshots: &mut Vec<Snapshot>) -> Result<(), Box<dyn std::error::Error>> {
    let mut rig = Rig::load(1.0 / 60.0, 8)?;
    let dt = f64::from(rig.world.integration_parameters.dt);
    let waypoints = rig.waypoints()?;
    let steps = ((3.0 * LEG_SECONDS + HOLD_SECONDS) / dt).round() as usize;
    let mut peaks: Vec<Peak> = (0..4).map(|_| Peak::default()).collect();
    let mut failed = 0;
    for step in 1..=steps {
        let t = step as f64 * dt;
        failed += rig.step_to(&Rig::path(&waypoints, t))?.failed;
        let part = ((t / LEG_SECONDS).ceil() as usize).clamp(1, 4) - 1;
        peaks[part].add(rig.rod(), || format!("t = {t:.3} s"));
        let at_pose = (1..=3).any(|leg| (t - leg as f64 * LEG_SECONDS).abs() < 0.5 * dt);
        if step == 1 || at_pose {
            snapshots.extend(snapshot(rig.rod()));
        }
    }
    let names = ["leg P0 → P1", "leg P1 → P2", "leg P2 → P3", "P3 held 4 s"];
    for (name, peak) in names.iter().zip(&peaks) {
        row(&format!("glass-fibre rig, {name}"), "rod", peak, None);
    }
    eprintln!("rig: {steps} steps, {failed} failed rod steps");
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "| scene, path | rod | peak von Mises (MPa) | closed form (MPa) | at s (m) | when | / typical allowable {:.0} MPa |",
        TYPICAL_ALLOWABLE * 1e-6
    );
    println!("|---|---|---:|---:|---:|---|---:|");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let plot = match args.as_slice() {
        [] => None,
        [flag, file] if flag == "--plot" => Some(file.clone()),
        _ => return Err("usage: peak_stress [--plot FILE.svg]".into()),
    };
    let (mut planar, mut spatial) = (Vec::new(), Vec::new());
    manipulator(&mut planar)?;
    rig(&mut spatial)?;
    if let Some(file) = plot {
        picture(&file, &planar, &spatial)?;
        eprintln!("wrote {file}");
    }
    Ok(())
}

/// A rod's centreline (x, z: the manipulator's plane, and the rig's side view) and each
/// element's utilisation (its joint section's von Mises stress over the allowable).
struct Snapshot {
    points: Vec<(f64, f64)>,
    utilisation: Vec<f64>,
}

fn snapshot(link: &RodLink) -> Option<Snapshot> {
    let shape = link.shape()?;
    let k = shape.von_mises.len();
    (k >= 3).then(|| Snapshot {
        points: shape.points.iter().map(|p| (p.x, p.z)).collect(),
        utilisation: shape.von_mises[1..k - 1]
            .iter()
            .map(|s| s / TYPICAL_ALLOWABLE)
            .collect(),
    })
}

/// The colour of a utilisation u on a log scale: blue at 0.1, green at 1, red from 10.
fn colour(u: f64) -> plotters::style::HSLColor {
    let t = ((u.max(1e-12).log10() + 1.0) / 2.0).clamp(0.0, 1.0);
    plotters::style::HSLColor(240.0 / 360.0 * (1.0 - t), 0.9, 0.45)
}

fn picture(
    file: &str,
    planar: &[Snapshot],
    spatial: &[Snapshot],
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let root = SVGBackend::new(file, (980, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (panels, bar) = root.split_horizontally(880);
    let (left, right) = panels.split_horizontally(400);
    let scenes = [
        (left, "manipulator, q1 = 0.2 … 0.8 rad", planar),
        (right, "glass-fibre rig, P0 … P3 (side view)", spatial),
    ];
    for (area, title, snaps) in scenes {
        let all = snaps.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut z0, mut z1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, z) in all {
            (x0, x1, z0, z1) = (x0.min(x), x1.max(x), z0.min(z), z1.max(z));
        }
        let pad = 0.05 * (x1 - x0).max(z1 - z0);
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d((x0 - pad)..(x1 + pad), (z0 - pad)..(z1 + pad))?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("z (m)")
            .draw()?;
        for snap in snaps {
            for (pair, u) in snap.points.windows(2).zip(&snap.utilisation) {
                chart.draw_series(LineSeries::new(
                    pair.iter().copied(),
                    colour(*u).stroke_width(4),
                ))?;
            }
        }
    }
    // the colour bar: log10 u from −1 to 1
    let mut chart = ChartBuilder::on(&bar)
        .caption("σ_vM / 300 MPa", ("sans-serif", 13))
        .margin(10)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..1.0, -1.0..1.0)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_labels(5)
        .y_label_formatter(&|v| format!("{:.2}", 10f64.powf(*v)))
        .draw()?;
    chart.draw_series((0..100).map(|i| {
        let v = -1.0 + 2.0 * f64::from(i) / 100.0;
        Rectangle::new([(0.0, v), (1.0, v + 0.02)], colour(10f64.powf(v)).filled())
    }))?;
    root.present()?;
    Ok(())
}
