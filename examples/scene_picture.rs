//! Runs a URDF scene headless with `--ramp` motor targets (as `rodchain simulate` does) and draws its rods and rigid links at chosen times in 3-D projection into an SVG file.
//!
//! `cargo run --release --example scene_picture -- urdf/wrist_twist.urdf --ramp
//! wrist_roll=1.5@2 --ramp wrist_pitch=0.6@2 --seconds 4 --out docs/figures/wrist_twist.svg`.
//! Options: `--ramp joint=value@T` or `joint=value@T0..T1` (from the file's target at t = 0,
//! repeatable), `--seconds S` (default 4), `--snapshots t1,t2,…` (default 0 and the end),
//! `--dt S` (default 1/60), `--yaw A`, `--pitch A` (the projection, rad), `--out FILE.svg`,
//! `--title TEXT`, `--allowable PA` (an allowable stress for the rods without their own).
//! Rods are drawn from their solved centrelines (`Solution::shape`), each element
//! coloured by the von Mises stress at its centre section when the rod has a section shape
//! (`RodLink::shape`), with the colour bar: the utilisation σ_vM / σ_allow when every such
//! rod has an allowable stress (its `allowable_stress`, or `--allowable`), else σ_vM in
//! MPa; rigid links as segments from each joint's parent link frame to its child's (a
//! prismatic joint: its rail, 0.15 m either way along the axis through the child), and from
//! the bodies holding a rod's ends to those ends, as rapier has the bodies; one colour per
//! snapshot (the legend's; greys from light to black when the rods show their stresses),
//! with shadows.

#[path = "scenes/draw.rs"]
mod draw;

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::case::section_picture::StressScale;
use rodchain::rapier::convert::pose_to_na;
use rodchain::rapier::Rods;
use rodchain::urdf::{insert, parse, UrdfLoadOptions, UrdfScene};

struct Ramp {
    joint: String,
    value: f64,
    start: f64,
    end: f64,
}

fn parse_ramp(text: &str) -> Result<Ramp, String> {
    let form = || format!("--ramp: expected joint=value@T or joint=value@T0..T1, got `{text}`");
    let (joint, rest) = text.split_once('=').ok_or_else(form)?;
    let (value, times) = rest.split_once('@').ok_or_else(form)?;
    let number = |s: &str| s.trim().parse::<f64>().map_err(|_| form());
    let (start, end) = match times.split_once("..") {
        Some((a, b)) => (number(a)?, number(b)?),
        None => (0.0, number(times)?),
    };
    if end <= start {
        return Err(form());
    }
    Ok(Ramp {
        joint: joint.trim().into(),
        value: number(value)?,
        start,
        end,
    })
}

struct Args {
    file: String,
    ramps: Vec<Ramp>,
    seconds: f64,
    snapshots: Option<Vec<f64>>,
    dt: f64,
    out: String,
    title: Option<String>,
    yaw: f64,
    pitch: f64,
    allowable: Option<f64>,
}

fn args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut a = Args {
        file: String::new(),
        ramps: Vec::new(),
        seconds: 4.0,
        snapshots: None,
        dt: 1.0 / 60.0,
        out: String::new(),
        title: None,
        yaw: 0.6,
        pitch: 0.3,
        allowable: None,
    };
    while let Some(arg) = it.next() {
        let mut value = || it.next().ok_or(format!("{arg} needs a value"));
        let number = |v: String| v.parse::<f64>().map_err(|e| format!("`{v}`: {e}"));
        match arg.as_str() {
            "--ramp" => a.ramps.push(parse_ramp(&value()?)?),
            "--seconds" => a.seconds = number(value()?)?,
            "--dt" => a.dt = number(value()?)?,
            "--out" => a.out = value()?,
            "--title" => a.title = Some(value()?),
            "--yaw" => a.yaw = number(value()?)?,
            "--pitch" => a.pitch = number(value()?)?,
            "--allowable" => a.allowable = Some(number(value()?)?).filter(|v| *v > 0.0),
            "--snapshots" => {
                a.snapshots = Some(
                    value()?
                        .split(',')
                        .map(|s| number(s.to_string()))
                        .collect::<Result<_, _>>()?,
                )
            }
            f if !f.starts_with("--") && a.file.is_empty() => a.file = f.into(),
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if a.file.is_empty() || a.out.is_empty() {
        return Err("usage: scene_picture FILE.urdf [--ramp j=v@T]… [--seconds S] [--snapshots t,…] [--dt S] [--yaw A] [--pitch A] [--allowable PA] --out FILE.svg [--title T]".into());
    }
    Ok(a)
}

/// A URDF joint as drawn: its links, and for a prismatic joint its axis in the child's frame.
struct Joint {
    parent: String,
    child: String,
    prismatic_axis: Option<Vector3<f64>>,
}

/// A polyline of a snapshot: a rod's centreline with, when the rod has a section shape,
/// each element's von Mises stress (its centre section's) and its allowable stress; or a
/// rigid link's segment.
struct Drawn {
    points: Vec<Point3<f64>>,
    stress: Option<(Vec<f64>, Option<f64>)>,
}

/// The rods' centrelines, then the rigid links' segments.
fn lines(world: &PhysicsWorld, rods: &Rods, scene: &UrdfScene, joints: &[Joint]) -> Vec<Drawn> {
    let pose = |link: &str| {
        scene
            .links
            .get(link)
            .map(|h| pose_to_na(world.bodies[*h].position()))
    };
    let origin = |p: nalgebra::Isometry3<f64>| Point3::from(p.translation.vector);
    let mut out: Vec<Drawn> = rods
        .iter()
        .filter_map(|(_, l)| {
            let points = l.solution()?.shape.clone();
            let stress = l.desc.stress.as_ref().and_then(|model| {
                let shape = l.shape()?;
                let k = shape.von_mises.len();
                (k == points.len() + 1)
                    .then(|| (shape.von_mises[1..k - 1].to_vec(), model.allowable_stress))
            });
            Some(Drawn { points, stress })
        })
        .collect();
    let plain = |points: Vec<Point3<f64>>| Drawn {
        points,
        stress: None,
    };
    for j in joints {
        match (pose(&j.parent), pose(&j.child), j.prismatic_axis) {
            (Some(_), Some(c), Some(axis)) => {
                let a = c.rotation * axis * 0.15;
                out.push(plain(vec![origin(c) - a, origin(c) + a]));
            }
            (Some(p), Some(c), None) => out.push(plain(vec![origin(p), origin(c)])),
            _ => {}
        }
    }
    for (_, link) in rods.iter() {
        let Some(s) = link.solution() else {
            continue;
        };
        let body_origin =
            |b: rapier3d::prelude::RigidBodyHandle| origin(pose_to_na(world.bodies[b].position()));
        out.push(plain(vec![body_origin(link.desc.base.body), s.shape[0]]));
        if let Some(body) = link.desc.tip.body() {
            out.push(plain(vec![
                body_origin(body),
                Point3::from(s.tip.translation.vector),
            ]));
        }
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a = args()?;
    let text = std::fs::read_to_string(&a.file).map_err(|e| format!("{}: {e}", a.file))?;
    let description = parse(&text, &a.file)?;
    let joints: Vec<Joint> = description
        .robot()
        .joints
        .iter()
        .map(|j| Joint {
            parent: j.parent.link.clone(),
            child: j.child.link.clone(),
            prismatic_axis: matches!(j.joint_type, rapier3d_urdf::urdf_rs::JointType::Prismatic)
                .then(|| Vector3::from(j.axis.xyz.0)),
        })
        .collect();
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = a.dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let scene = insert(
        description,
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )?;
    let from: HashMap<String, f64> = a
        .ramps
        .iter()
        .map(|r| Ok((r.joint.clone(), scene.joint_target(&world, &r.joint)?)))
        .collect::<Result<_, rodchain::urdf::UrdfError>>()?;
    let steps = (a.seconds / a.dt).round() as usize;
    let snapshots = a.snapshots.clone().unwrap_or(vec![0.0, a.seconds]);
    let mut taken: Vec<(f64, Vec<Drawn>)> = Vec::new();
    let mut failed = 0;
    for step in 1..=steps {
        let t = step as f64 * a.dt;
        for r in &a.ramps {
            let s = ((t - r.start) / (r.end - r.start)).clamp(0.0, 1.0);
            scene.set_joint_target(
                &mut world,
                &r.joint,
                from[&r.joint] + (r.value - from[&r.joint]) * s,
            )?;
        }
        failed += rods.step(&mut world).failed;
        let due = snapshots
            .iter()
            .any(|&s| (s - t).abs() < 0.5 * a.dt || (step == 1 && s < a.dt));
        if due {
            taken.push((t, lines(&world, &rods, &scene, &joints)));
        }
    }
    let points: Vec<Point3<f64>> = taken
        .iter()
        .flat_map(|(_, ls)| ls.iter().flat_map(|l| l.points.iter().copied()))
        .collect();
    let range = |f: fn(&Point3<f64>) -> f64| {
        let (lo, hi) = points
            .iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
        (lo, hi)
    };
    let (x, y, z) = (range(|p| p.x), range(|p| p.y), range(|p| p.z));
    // a cube around everything, so that the projection keeps proportions
    let half = 0.55
        * [x.1 - x.0, y.1 - y.0, z.1 - z.0]
            .into_iter()
            .fold(0.0, f64::max);
    let mid = |r: (f64, f64)| 0.5 * (r.0 + r.1);
    let view = draw::View {
        x: mid(x) - half..mid(x) + half,
        y: mid(y) - half..mid(y) + half,
        z: (mid(z) - half).min(0.0)..mid(z) + half,
        yaw: a.yaw,
        pitch: a.pitch,
    };
    // the rods with stresses share one scale: their utilisation when each has an allowable
    // stress (its own, or --allowable), else von Mises in MPa; each element's drawn value
    let per_allowable = taken
        .iter()
        .flat_map(|(_, ls)| ls.iter().filter_map(|l| l.stress.as_ref()))
        .all(|(_, own)| own.or(a.allowable).is_some());
    let value = |vm: f64, own: Option<f64>| match own.or(a.allowable) {
        Some(allowable) if per_allowable => vm / allowable,
        _ => vm * 1e-6,
    };
    let peak = taken
        .iter()
        .flat_map(|(_, ls)| ls.iter().filter_map(|l| l.stress.as_ref()))
        .flat_map(|(vm, own)| vm.iter().map(|s| value(*s, *own)))
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    let scale = peak.map(|p| match per_allowable {
        true => StressScale::utilisation(p),
        false => StressScale::new(p * 1e6, None),
    });
    let mut drawn = Vec::new();
    for (i, (t, ls)) in taken.iter().enumerate() {
        // with the rods in stress colours, the snapshots are greys, light to black
        let c = match scale {
            Some(_) => {
                let v = (170 * (taken.len() - 1 - i) / (taken.len() - 1).max(1)) as u8;
                plotters::style::RGBColor(v, v, v)
            }
            None => draw::snapshot_color(i),
        };
        for (k, l) in ls.iter().enumerate() {
            let width = if k < rods.iter().count() { 3 } else { 2 };
            let mut line = draw::Line::new(l.points.clone(), c, width);
            if let (Some((vm, own)), Some(scale)) = (&l.stress, &scale) {
                let colours = vm
                    .iter()
                    .map(|s| scale.colour_of_value(value(*s, *own)))
                    .collect();
                line = line.segments_coloured(colours);
            }
            drawn.push(if k == 0 {
                line.labelled(format!("t = {t:.2} s"))
            } else {
                line
            });
        }
    }
    let title = a.title.clone().unwrap_or_else(|| a.file.clone());
    draw::figure_with_bar(&a.out, &title, &view, &drawn, scale.as_ref())?;
    eprintln!(
        "{}: {steps} steps, {failed} failed rod steps; wrote {}",
        a.file, a.out
    );
    Ok(())
}
