//! Motion scenes that judge the coupling the way a dynamics person would, each against a
//! closed form that knows nothing of the coupling (issue 17, "What it must show"): a
//! payload ringing on a cantilever (`urdf/ring_down.urdf`), a payload spun on a horizontal
//! rod (`urdf/spinner.urdf`), two free bodies falling on a heavy rod (built in Rust), and an
//! elbow pushed into its limit beside a rod (`urdf/flexible_arm.urdf`). Each run returns
//! its measurements; the examples print them as tables and `tests/engine/motion.rs` asserts
//! the targets on them. Worlds are set up as `rodchain simulate` sets them: gravity
//! −9.81 m/s² along z, rapier at `substeps` × `sweeps`, `Rods::step` every step.
#![allow(dead_code, reason = "shared by examples and tests; each uses part")]

use std::f64::consts::{PI, TAU};
use std::path::Path;
use std::time::Instant;

use nalgebra::Vector3;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::rapier::convert::{rotation_to_na, vector_to_na};
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};

/// g \[m/s²\], along −z.
pub const G: f64 = 9.81;

/// A world as `rodchain simulate` makes it, with `dt` and `substeps` × `sweeps`.
pub fn world(dt: f64, substeps: usize, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -G as f32),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

/// `urdf/FILE` loaded into [`world`]`(dt, substeps, sweeps)`.
pub fn load_scene(
    file: &str,
    dt: f64,
    substeps: usize,
    sweeps: usize,
) -> Result<(PhysicsWorld, Rods, UrdfScene), String> {
    let mut w = world(dt, substeps, sweeps);
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    let scene = load(&path, &mut w, &mut rods, &UrdfLoadOptions::default())
        .map_err(|e| format!("{file}: {e}"))?;
    Ok((w, rods, scene))
}

/// "1/60" for dt = 1/60.
pub fn dt_label(dt: f64) -> String {
    format!("1/{:.0}", 1.0 / dt)
}

// ---------------------------------------------------------------------------------------
// the ring-down

/// The massless-rod reference of a rigid payload (mass m, rotational inertia J about its
/// centre of mass, which is the rod's tip) on a cantilever of length L and bending stiffness
/// EI, in the plane of the motion.
///
/// The tip's two degrees of freedom q = (w, θ) (deflection and slope) see the cantilever's
/// tip stiffness, the inverse of its compliance (Euler–Bernoulli; a tip force F and moment
/// M give w = FL³/3EI + ML²/2EI, θ = FL²/2EI + ML/EI):
///
///   K = EI/L³ · [[12, −6L], [−6L, 4L²]],   M = diag(m, J).
///
/// det(K − ω²M) = 0 with a = EI/L³:  mJ ω⁴ − (12aJ + 4aL²m) ω² + 12a²L² = 0, whose lower
/// root is ω² = 2C / (B + √(B² − 4AC)), A = mJ, B = 12aJ + 4aL²m, C = 12a²L² (the stable
/// form of the quadratic's small root). J → 0 gives the point mass's ω² = 3a/m; a small J
/// lowers it by the factor (1 + 3J/(mL²))^(−½) to first order.
#[derive(Clone, Copy, Debug)]
pub struct RingReference {
    /// f \[Hz\] of the payload with its rotational inertia.
    pub frequency: f64,
    /// f \[Hz\] of a point mass m (J = 0): √(3EI/(mL³))/2π.
    pub point_mass_frequency: f64,
    /// The static sag under the payload's weight, mgL³/3EI \[m\]: the oscillation's centre
    /// and, released from the straight rod, its amplitude.
    pub sag: f64,
}

impl RingReference {
    /// The reference for a payload of `mass` and `inertia` on a rod of `length` and `ei`.
    pub fn new(mass: f64, inertia: f64, length: f64, ei: f64) -> Self {
        let a = ei / length.powi(3);
        let (qa, qb, qc) = (
            mass * inertia,
            12.0 * a * inertia + 4.0 * a * length * length * mass,
            12.0 * a * a * length * length,
        );
        let omega2 = 2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt());
        Self {
            frequency: omega2.sqrt() / TAU,
            point_mass_frequency: (3.0 * a / mass).sqrt() / TAU,
            sag: mass * G * length.powi(3) / (3.0 * ei),
        }
    }
}

/// What a ring-down run measured.
#[derive(Clone, Debug)]
pub struct RingDown {
    /// The time step \[s\].
    pub dt: f64,
    /// rapier's substeps × sweeps, and the most `Rods::step` took (substeps of the world
    /// step × sweeps).
    pub rapier: (usize, usize),
    /// The most (world substeps, sweeps) a step took.
    pub most: (usize, usize),
    /// The reference.
    pub reference: RingReference,
    /// The measured frequency \[Hz\] (NaN without two upward crossings of the sag level).
    pub frequency: f64,
    /// Full periods measured.
    pub periods: usize,
    /// The amplitude kept per period, the geometric mean of successive peak ratios
    /// (NaN without two periods).
    pub amplitude_ratio: f64,
    /// The first swing below the sag level in the first period over the reference sag: 1
    /// for the undamped ring (down to twice the sag), 0 when the payload settles onto the
    /// sag without overshooting it.
    pub first_peak: f64,
    /// The tip's last distance from the sag level over the reference sag.
    pub last_offset: f64,
    /// Rod solves that failed.
    pub failed: usize,
    /// Wall time per `Rods::step` \[µs\].
    pub micros_per_step: f64,
}

/// Upward crossings of `level` by the samples (t, x), linearly interpolated.
fn upward_crossings(samples: &[(f64, f64)], level: f64) -> Vec<f64> {
    samples
        .windows(2)
        .filter_map(|w| {
            let ((t0, x0), (t1, x1)) = (w[0], w[1]);
            (x0 < level && x1 >= level).then(|| t0 + (t1 - t0) * (level - x0) / (x1 - x0))
        })
        .collect()
}

/// A ringing signal's frequency and decay, measured without fitting a model.
#[derive(Clone, Copy, Debug)]
pub struct Ring {
    /// Full periods between the first and the last upward crossing of the level.
    pub periods: usize,
    /// periods / (time from the first to the last upward crossing) \[Hz\] (NaN without two
    /// crossings).
    pub frequency: f64,
    /// (A_last / A_first)^(1/(periods − 1)), A the highest point above the level in each full
    /// period: the geometric mean of the amplitude kept per period (NaN without two periods).
    pub amplitude_ratio: f64,
    /// The deepest point below the level within the first `period_guess`.
    pub first_overshoot: f64,
}

impl Ring {
    /// Measures samples (t, x) about `level`; `period_guess` bounds the first overshoot's
    /// window.
    pub fn measure(samples: &[(f64, f64)], level: f64, period_guess: f64) -> Self {
        let ups = upward_crossings(samples, level);
        let periods = ups.len().saturating_sub(1);
        let frequency = if periods > 0 {
            periods as f64 / (ups[periods] - ups[0])
        } else {
            f64::NAN
        };
        let peaks: Vec<f64> = ups
            .windows(2)
            .map(|c| {
                samples
                    .iter()
                    .filter(|(t, _)| *t >= c[0] && *t <= c[1])
                    .map(|(_, x)| x - level)
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let amplitude_ratio = match (peaks.first(), peaks.last()) {
            (Some(a), Some(b)) if peaks.len() > 1 && *a > 0.0 => {
                (b / a).max(0.0).powf(1.0 / (peaks.len() - 1) as f64)
            }
            _ => f64::NAN,
        };
        let t0 = samples.first().map_or(0.0, |s| s.0);
        let first_overshoot = samples
            .iter()
            .filter(|(t, _)| *t <= t0 + period_guess)
            .map(|(_, x)| level - x)
            .fold(0.0, f64::max);
        Self {
            periods,
            frequency,
            amplitude_ratio,
            first_overshoot,
        }
    }
}

/// Releases `urdf/ring_down.urdf`'s payload from the straight rod and follows the tip for
/// `seconds`: the frequency from the upward crossings of the sag level (full periods between
/// the first and the last), the amplitude per period from the peaks above the level between
/// successive crossings.
pub fn ring_down(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    seconds: f64,
) -> Result<RingDown, String> {
    let (mut w, mut rods, scene) = load_scene("ring_down.urdf", dt, substeps, sweeps)?;
    let link = rods.by_name("beam").ok_or("no rod `beam`")?;
    let rod = link.desc.rod;
    let payload = scene.links["payload"];
    let body = &w.bodies[payload];
    let (mass, inertia) = (
        f64::from(body.mass()),
        f64::from(body.mass_properties().local_mprops.principal_inertia().y),
    );
    let reference = RingReference::new(mass, inertia, rod.length, rod.bending_stiffness_y());
    let z0 = f64::from(body.translation().z);
    let mut samples = Vec::new();
    let (mut failed, mut most, mut wall) = (0, (0, 0), 0.0);
    let steps = (seconds / dt).round() as usize;
    for step in 1..=steps {
        let start = Instant::now();
        let r = rods.step(&mut w);
        wall += start.elapsed().as_secs_f64();
        failed += r.failed;
        most = most.max((r.substeps, r.sweeps));
        let z = f64::from(w.bodies[payload].translation().z) - z0;
        samples.push((step as f64 * dt, z));
    }
    let level = -reference.sag;
    let ring = Ring::measure(&samples, level, 1.0 / reference.frequency);
    let last_offset = samples
        .last()
        .map_or(f64::NAN, |(_, z)| (z - level) / reference.sag);
    Ok(RingDown {
        dt,
        rapier: (substeps, sweeps),
        most,
        reference,
        frequency: ring.frequency,
        periods: ring.periods,
        amplitude_ratio: ring.amplitude_ratio,
        first_peak: ring.first_overshoot / reference.sag,
        last_offset,
        failed,
        micros_per_step: wall / steps as f64 * 1e6,
    })
}

// ---------------------------------------------------------------------------------------
// the spinner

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
    let mass = f64::from(w.bodies[payload].mass());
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
        let start = Instant::now();
        let r = rods.step(&mut w);
        wall += start.elapsed().as_secs_f64();
        failed += r.failed;
        if step + window <= steps {
            continue;
        }
        let b = &w.bodies[payload];
        let p = vector_to_na(b.center_of_mass());
        let radius = p.xy().norm();
        let radial_out = Vector3::new(p.x, p.y, 0.0) / radius;
        let along = Vector3::z().cross(&radial_out);
        // the payload's orbital rate about the axis, (r × v)_z / r², not its own spin
        let v = vector_to_na(b.linvel());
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

// ---------------------------------------------------------------------------------------
// two bodies on a heavy rod, falling

/// What a free fall of two bodies joined by a heavy rod measured.
#[derive(Clone, Debug)]
pub struct Fall {
    /// The time step \[s\].
    pub dt: f64,
    /// Whether the rod's mass was lumped into the bodies.
    pub lumped: bool,
    /// The rod's mass over the two bodies' \[1\].
    pub mass_ratio: f64,
    /// The two bodies' mean vertical acceleration over the fall, (v_z(0) − v_z(T))/T, each
    /// \[m/s²\].
    pub accelerations: [f64; 2],
    /// The largest angle either body turned by \[rad\].
    pub rotation: f64,
    /// The largest angle between the two bodies' rotations \[rad\].
    pub relative_rotation: f64,
    /// The largest change of the distance between the bodies' centres \[m\].
    pub separation_change: f64,
    /// The bound on the turn the lumping leaves (see [`Fall::turn_bound`]) \[rad\].
    pub turn_bound: f64,
    /// What the bodies' acceleration would be if the rod's weight were applied without its
    /// mass: g (1 + m_rod / (m_a + m_b)) \[m/s²\].
    pub weight_without_mass: f64,
    /// Rod solves that failed.
    pub failed: usize,
}

impl Fall {
    /// θ = wL³/(48EI) \[rad\], w = ρAg, the turn lumping leaves in free fall (Euler–Bernoulli).
    /// The solve loads the rod with its weight along its length; the inertia that balances it
    /// in free fall sits in the lumps, the half rods' centres L/4 inside the attachments. So in
    /// the falling frame each body balances the lump's d'Alembert force wL/2 on an arm of L/4
    /// by the rod's end moment: M₀ = wL²/8, where the straight clamped rod would carry wL²/12.
    /// A beam under w with hogging end moments M₀ has the end slope wL³/(24EI) − M₀L/(2EI)
    /// = −wL³/(48EI): the ends turn up by θ, and, released from the straight rod, swing about
    /// it: each body by at most 2θ, the two in opposite senses, at most 4θ apart. (Lumps at the
    /// attachment points would leave M₀ = 0, the simply supported shape: twice the turn.)
    pub fn turn_bound(rod: &Rod) -> f64 {
        let w = rod.material.density * rod.section.area * G;
        w * rod.length.powi(3) / (48.0 * rod.bending_stiffness_y())
    }
}

/// Two 0.1 kg balls (r = 2 cm) joined by a clamped steel rod (0.4 m, r = 4 mm, 158 g, with
/// its weight), horizontal along x, released from rest for `seconds` without anything else
/// in the world. Built as `docs/from-rust.md`'s readers would, with `RodLinkBuilder::clamp`.
///
/// `lump_mass` false leaves the rod massless to rapier (`Rods::lump_mass`): the weight
/// without the mass.
pub fn fall(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    seconds: f64,
    lump_mass: bool,
) -> Result<Fall, String> {
    let mut w = world(dt, substeps, sweeps);
    let ball = |w: &mut PhysicsWorld, x: f32| {
        w.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(x, 0.0, 1.0)),
            ColliderBuilder::ball(0.02).mass(0.1),
        )
        .0
    };
    let length = 0.4;
    let (a, b) = (ball(&mut w, 0.0), ball(&mut w, length as f32));
    let rod = Rod::new(length, Section::circle(4e-3), Material::STEEL);
    let mut rods = Rods::new();
    rods.lump_mass = lump_mass;
    // the rod's base frame turns its +z onto the world's +x
    let base_frame = rapier3d::prelude::Pose::from_parts(
        Vector::ZERO,
        rapier3d::prelude::Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
    );
    rods.insert(
        &mut w,
        RodLinkBuilder::clamp(rod, a, b)
            .base_frame(base_frame)
            .segments(20),
    )
    .map_err(|e| e.to_string())?;
    let rod_mass = rod.material.density * rod.section.area * rod.length;
    let bodies_mass = 0.2;
    let start: Vec<_> = [a, b]
        .iter()
        .map(|h| {
            let body = &w.bodies[*h];
            (
                vector_to_na(body.center_of_mass()),
                rotation_to_na(*body.rotation()),
            )
        })
        .collect();
    let gap0 = (start[1].0 - start[0].0).norm();
    let (mut rotation, mut relative, mut gap, mut failed) = (0.0f64, 0.0f64, 0.0f64, 0);
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        failed += rods.step(&mut w).failed;
        let now: Vec<_> = [a, b]
            .iter()
            .map(|h| {
                let body = &w.bodies[*h];
                (
                    vector_to_na(body.center_of_mass()),
                    rotation_to_na(*body.rotation()),
                )
            })
            .collect();
        for (n, s) in now.iter().zip(&start) {
            rotation = rotation.max(s.1.angle_to(&n.1));
        }
        relative = relative.max((now[0].1.inverse() * now[1].1).angle());
        gap = gap.max(((now[1].0 - now[0].0).norm() - gap0).abs());
    }
    let accelerations = [a, b].map(|h| -f64::from(w.bodies[h].linvel().z) / seconds);
    Ok(Fall {
        dt,
        lumped: lump_mass,
        mass_ratio: rod_mass / bodies_mass,
        accelerations,
        rotation,
        relative_rotation: relative,
        separation_change: gap,
        turn_bound: Fall::turn_bound(&rod),
        weight_without_mass: G * (1.0 + rod_mass / bodies_mass),
        failed,
    })
}

// ---------------------------------------------------------------------------------------
// an elbow pushed into its limit beside a rod

/// What the joint-limit scene measured over its last second.
#[derive(Clone, Debug)]
pub struct JointLimit {
    /// The time step \[s\].
    pub dt: f64,
    /// The elbow's target and its limit \[rad\].
    pub target: f64,
    /// See `target`.
    pub limit: f64,
    /// The elbow's mean angle \[rad\].
    pub elbow: f64,
    /// Half the elbow angle's range \[rad\].
    pub elbow_swing: f64,
    /// The forearm's mean force on the payload, its magnitude \[N\].
    pub force: f64,
    /// Half the range of that magnitude \[N\].
    pub force_swing: f64,
    /// The payload's weight \[N\].
    pub weight: f64,
    /// Rod solves that failed.
    pub failed: usize,
}

/// `urdf/flexible_arm.urdf` with the elbow's target at 3.0 rad, beyond its 2.5 rad limit (as
/// `rodchain simulate urdf/flexible_arm.urdf --target elbow=3.0`), for `seconds`.
pub fn joint_limit(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    seconds: f64,
) -> Result<JointLimit, String> {
    let (mut w, mut rods, scene) = load_scene("flexible_arm.urdf", dt, substeps, sweeps)?;
    let target = 3.0;
    scene
        .set_joint_target(&mut w, "elbow", target)
        .map_err(|e| e.to_string())?;
    let payload = scene.links["payload"];
    let weight = f64::from(w.bodies[payload].mass()) * G;
    let steps = (seconds / dt).round() as usize;
    let window = (1.0 / dt).round() as usize;
    let mut failed = 0;
    let (mut angles, mut forces) = (Vec::new(), Vec::new());
    for step in 1..=steps {
        failed += rods.step(&mut w).failed;
        if step + window > steps {
            angles.push(scene.joint_position(&w, "elbow").unwrap_or(f64::NAN));
            forces.push(
                rods.by_name("forearm")
                    .and_then(|l| l.tip_reaction())
                    .map_or(f64::NAN, |r| r.force.norm()),
            );
        }
    }
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        (mean, 0.5 * (hi - lo))
    };
    let (elbow, elbow_swing) = stats(&angles);
    let (force, force_swing) = stats(&forces);
    Ok(JointLimit {
        dt,
        target,
        limit: 2.5,
        elbow,
        elbow_swing,
        force,
        force_swing,
        weight,
        failed,
    })
}
