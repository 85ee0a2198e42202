//! Issue 17, item 6, measured (not fixed): the f32 noise in the wrenches of rod-held bodies.
//! Two scenes built in Rust, each settled for 5 s (rapier at 32 substeps × 8 sweeps, gravity
//! −9.81 m/s² along z, no body asleep), the rod's force on its tip body over the last second:
//!
//! - **two rods in series**: a fixed wall, a steel rod (0.3 m, r = 4 mm) to a 0.1 kg ball,
//!   a second such rod to another 0.1 kg ball, all along x at z = 1 m;
//! - **a stiff steel tool**: a fixed base, a steel rod of 0.1 m and r = 3 mm along x at
//!   z = 1 m, a 1 g ball at its tip.
//!
//! Columns: the tip body's weight W (its own mass, without the rods' lumps, × g), the mean
//! force against W upwards (|mean − W ẑ| / W), split along the rod's tip tangent (N) and
//! across it (/W), half the range of the force's magnitude (/W), and the f32 bound
//! EA/L·ulp(x) of the rod's ends' largest coordinate x (N).
//! `cargo run --release --example wrench_noise` (`-- --dt S` for other steps).

#[path = "scenes/motion.rs"]
mod motion;

use nalgebra::Vector3;
use rapier3d::prelude::{
    ColliderBuilder, PhysicsWorld, RigidBodyActivation, RigidBodyBuilder, RigidBodyHandle, Vector,
};
use rodchain::rapier::{RodHandle, RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};

use motion::{dt_label, steps_from_args, world, G};

/// The rod's base frame turning its +z onto the world's +x.
fn along_x() -> rapier3d::prelude::Pose {
    rapier3d::prelude::Pose::from_parts(
        Vector::ZERO,
        rapier3d::prelude::Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
    )
}

fn ball(w: &mut PhysicsWorld, x: f32, mass: f32) -> RigidBodyHandle {
    w.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(x, 0.0, 1.0)),
        ColliderBuilder::ball(0.01).mass(mass),
    )
    .0
}

/// Builds a scene: the world, the rods, the measured rod and its tip body.
fn scene(
    dt: f64,
    series: bool,
) -> Result<(PhysicsWorld, Rods, RodHandle, RigidBodyHandle), String> {
    let mut w = world(dt, 32, 8);
    let wall = w.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, 1.0)));
    let mut rods = Rods::new();
    let (handle, tip) = if series {
        let (length, r) = (0.3, 4e-3);
        let b = ball(&mut w, length as f32, 0.1);
        let c = ball(&mut w, 2.0 * length as f32, 0.1);
        let rod = Rod::new(length, Section::circle(r), Material::STEEL);
        rods.insert(
            &mut w,
            RodLinkBuilder::clamp(rod, wall, b)
                .base_frame(along_x())
                .segments(20),
        )
        .map_err(|e| e.to_string())?;
        let h = rods
            .insert(
                &mut w,
                RodLinkBuilder::clamp(rod, b, c)
                    .base_frame(along_x())
                    .segments(20),
            )
            .map_err(|e| e.to_string())?;
        (h, c)
    } else {
        let rod = Rod::new(0.1, Section::circle(3e-3), Material::STEEL);
        let b = ball(&mut w, 0.1, 1e-3);
        let h = rods
            .insert(
                &mut w,
                RodLinkBuilder::clamp(rod, wall, b)
                    .base_frame(along_x())
                    .segments(20),
            )
            .map_err(|e| e.to_string())?;
        (h, b)
    };
    for (_, body) in w.bodies.iter_mut() {
        *body.activation_mut() = RigidBodyActivation::cannot_sleep();
    }
    Ok((w, rods, handle, tip))
}

fn main() {
    println!("| scene | dt (s) | tip body's weight W (N) | mean force vs W | along the tip tangent (N) | across it / W | magnitude swing / W | EA/L·ulp (N) | failed rod steps |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for dt in steps_from_args() {
        for (name, series) in [
            ("two rods in series, the second's tip", true),
            ("a stiff steel tool, 1 g payload", false),
        ] {
            let (mut w, mut rods, handle, tip) = scene(dt, series).unwrap_or_else(|e| {
                eprintln!("wrench_noise: {e}");
                std::process::exit(2);
            });
            let weight = rods.own_mass(&w, tip).map_or(f64::NAN, |m| m.0) * G;
            let steps = (5.0 / dt).round() as usize;
            let window = (1.0 / dt).round() as usize;
            let (mut forces, mut tangents) = (Vec::new(), Vec::new());
            let (mut failed, mut largest) = (0, 0.0f64);
            for step in 1..=steps {
                failed += rods.step(&mut w).failed;
                if step + window > steps {
                    let Some(link) = rods.get(handle) else {
                        continue;
                    };
                    let (Some(f), Some(s)) = (link.tip_reaction(), link.solution()) else {
                        continue;
                    };
                    forces.push(f.force);
                    tangents.push(s.tip.rotation * Vector3::z());
                    for p in [s.shape[0].coords, s.tip.translation.vector] {
                        largest = largest.max(p.amax());
                    }
                }
            }
            let n = forces.len() as f64;
            let mean = forces.iter().sum::<Vector3<f64>>() / n;
            let t = (tangents.iter().sum::<Vector3<f64>>() / n).normalize();
            let d = mean - Vector3::z() * weight;
            let mags: Vec<f64> = forces.iter().map(|f| f.norm()).collect();
            let (lo, hi) = mags
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            let noise = rods.get(handle).map_or(f64::NAN, |l| {
                let r = &l.desc.rod;
                r.material.youngs_modulus * r.section.area / r.length
            }) * f64::from(f32::EPSILON)
                * largest;
            println!(
                "| {name} | {} | {weight:.4e} | {:.2e} | {:.3e} | {:.2e} | {:.2e} | {noise:.3e} | {failed} |",
                dt_label(dt),
                d.norm() / weight,
                t.dot(&d),
                (d - t * t.dot(&d)).norm() / weight,
                0.5 * (hi - lo) / weight,
            );
        }
    }
}
