//! The spinner: a payload spun on a horizontal rod by a velocity motor, against Newton's law
//! for its orbit (part of `motion`).

use std::f64::consts::PI;
use std::time::Instant;

use nalgebra::Vector3;
use rodchain::rapier::convert::vector_to_na;

use super::{load_scene, G};

/// What a spinner run measured, averaged over the last second.
#[derive(Clone, Debug)]
pub struct Spinner {
    /// The time step \[s\].
    pub dt: f64,
    /// The motor's final target \[rad/s\].
    pub target: f64,
    /// The payload's mean orbital angular speed about the axis, (r × v)_z / r² \[rad/s\].
    pub omega: f64,
    /// The payload centre's mean distance from the axis \[m\].
    pub radius: f64,
    /// m ω² r \[N\] with the measured ω and r (mean of the per-step values).
    pub centripetal: f64,
    /// The rod's force on the payload: inwards (radial), along the motion (tangential),
    /// upwards (vertical), means \[N\].
    pub radial: f64,
    /// See `radial`.
    pub tangential: f64,
    /// See `radial`.
    pub vertical: f64,
    /// The payload's weight m g \[N\].
    pub weight: f64,
    /// The spin motor's mean torque on the hub \[N·m\].
    pub motor_torque: f64,
    /// The largest minus the least radial force over the last second, halved \[N\].
    pub radial_swing: f64,
    /// Rod solves that failed.
    pub failed: usize,
    /// Wall time per `Rods::step` \[µs\].
    pub micros_per_step: f64,
}

impl Spinner {
    /// (radial − m ω² r) / m ω² r.
    pub fn radial_error(&self) -> f64 {
        (self.radial - self.centripetal) / self.centripetal
    }
    /// tangential / m ω² r.
    pub fn tangential_error(&self) -> f64 {
        self.tangential / self.centripetal
    }
    /// (vertical − m g) / m g.
    pub fn vertical_error(&self) -> f64 {
        (self.vertical - self.weight) / self.weight
    }
    /// The motor's torque over the centripetal force's lever, m ω² r · r: the tangential
    /// force at the payload that the torque would be.
    pub fn torque_error(&self) -> f64 {
        self.motor_torque / (self.centripetal * self.radius)
    }
}

/// Spins `urdf/spinner.urdf` up to `target` rad/s over `ramp` seconds (the velocity target
/// ω(t) = target·½(1 − cos πt/ramp), whose acceleration starts and ends at 0 so the rod's
/// mode is barely excited), holds it to `seconds`, and averages the last second.
pub fn spinner(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    target: f64,
    ramp: f64,
    seconds: f64,
) -> Result<Spinner, String> {
    let (mut w, mut rods, scene) = load_scene("spinner.urdf", dt, substeps, sweeps)?;
    let payload = scene.links["payload"];
    // its own mass (a rod with weight would have lumped part of itself into the body)
    let mass = rods.own_mass(&w, payload).map_or(f64::NAN, |m| m.0);
    let steps = (seconds / dt).round() as usize;
    let window = (1.0 / dt).round() as usize;
    let (mut failed, mut wall) = (0, 0.0);
    let mut rows: Vec<[f64; 7]> = Vec::new();
    for step in 1..=steps {
        let t = step as f64 * dt;
        let s = if t < ramp {
            0.5 * (1.0 - (PI * t / ramp).cos())
        } else {
            1.0
        };
        scene
            .set_joint_target(&mut w, "spin", target * s)
            .map_err(|e| e.to_string())?;
        // the payload where the step's solve sees it: the rod's force is solved at the
        // poses a step starts from and acts over it (the pair turns by ω·dt in the step)
        let b = &w.bodies[payload];
        let (p, v) = (vector_to_na(b.center_of_mass()), vector_to_na(b.linvel()));
        let start = Instant::now();
        let r = rods.step(&mut w);
        wall += start.elapsed().as_secs_f64();
        failed += r.failed;
        if step + window <= steps {
            continue;
        }
        let radius = p.xy().norm();
        let radial_out = Vector3::new(p.x, p.y, 0.0) / radius;
        let along = Vector3::z().cross(&radial_out);
        // the payload's orbital rate about the axis, (r × v)_z / r², not its own spin
        let omega = (p.x * v.y - p.y * v.x) / (radius * radius);
        let force = rods
            .by_name("arm")
            .and_then(|l| l.tip_reaction())
            .map_or(Vector3::repeat(f64::NAN), |r| r.force);
        let torque = scene
            .joint_motor_effort(&w, "spin", r.substep_dt)
            .unwrap_or(f64::NAN);
        rows.push([
            omega,
            radius,
            mass * omega * omega * radius,
            -force.dot(&radial_out),
            force.dot(&along) * target.signum(),
            force.z,
            torque,
        ]);
    }
    let mean = |i: usize| rows.iter().map(|r| r[i]).sum::<f64>() / rows.len() as f64;
    let (lo, hi) = rows
        .iter()
        .map(|r| r[3])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    Ok(Spinner {
        dt,
        target,
        omega: mean(0),
        radius: mean(1),
        centripetal: mean(2),
        radial: mean(3),
        tangential: mean(4),
        vertical: mean(5),
        weight: mass * G,
        motor_torque: mean(6),
        radial_swing: 0.5 * (hi - lo),
        failed,
        micros_per_step: wall / steps as f64 * 1e6,
    })
}
