//! Two free bodies falling on a heavy rod, and an elbow pushed into its limit beside a rod
//! (part of `motion`).

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{ColliderBuilder, JointAxis, PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::rapier::convert::{rotation_to_na, vector_to_na};
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};

use super::{load_scene, world, G};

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
    /// Over the last 100 steps: half the range of the force's component across the rod's
    /// tip tangent (the load-bearing part; the axial part carries the f32 noise of the
    /// poses, EA/L·ulp: `docs/coupling.md`, Limits) \[N\].
    pub transverse_swing: f64,
    /// Over the last 100 steps: half the range of the force's magnitude \[N\].
    pub last_swing: f64,
    /// |mean force over the last 100 steps − the payload's weight, upwards| / weight: the
    /// rod carries the payload at rest (statics: nothing else touches it).
    pub weight_error: f64,
    /// The part of that mean's difference from the weight across the rod's mean tip
    /// tangent, over the weight (the load-bearing components against statics).
    pub weight_error_across: f64,
    /// The part along the tangent \[N\] (the f32 bias of the poses: `docs/coupling.md`,
    /// Limits).
    pub axial_bias: f64,
    /// The axial noise bound EA/L·ulp(x) of the rod's ends' largest coordinate x \[N\].
    pub axial_noise: f64,
}

/// `urdf/flexible_arm.urdf` with the elbow's target at 3.0 rad, beyond its 2.5 rad limit (as
/// `rodchain simulate urdf/flexible_arm.urdf --target elbow=3.0`), for `seconds`; the target
/// held at the limit as `set_joint_target` holds it, or (`held_at_limit` false) set beyond it
/// on rapier's joint.
pub fn joint_limit(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    seconds: f64,
    held_at_limit: bool,
) -> Result<JointLimit, String> {
    let (mut w, mut rods, scene) = load_scene("flexible_arm.urdf", dt, substeps, sweeps)?;
    let target = 3.0;
    scene
        .set_joint_target(&mut w, "elbow", target)
        .map_err(|e| e.to_string())?;
    if !held_at_limit {
        // the target beyond the limit, set on rapier's joint past `set_joint_target`
        let joint = w
            .impulse_joints
            .get_mut(scene.motors["elbow"], true)
            .ok_or("no elbow joint")?;
        let m = joint.data.motors[JointAxis::AngX as usize];
        joint
            .data
            .set_motor_position(JointAxis::AngX, target as f32, m.stiffness, m.damping);
    }
    let payload = scene.links["payload"];
    // its own weight: rapier's mass includes half the forearm, lumped (the rod carries its weight)
    let weight = rods.own_mass(&w, payload).map_or(f64::NAN, |m| m.0) * G;
    let steps = (seconds / dt).round() as usize;
    let window = (1.0 / dt).round() as usize;
    let mut failed = 0;
    let (mut angles, mut forces) = (Vec::new(), Vec::new());
    let (mut vectors, mut across, mut tangents) = (Vec::new(), Vec::new(), Vec::new());
    let mut largest_coordinate = 0.0_f64;
    for step in 1..=steps {
        failed += rods.step(&mut w).failed;
        let link = rods.by_name("forearm");
        let f = link
            .and_then(|l| l.tip_reaction())
            .map_or(Vector3::repeat(f64::NAN), |r| r.force);
        if step + window > steps {
            angles.push(scene.joint_position(&w, "elbow").unwrap_or(f64::NAN));
            forces.push(f.norm());
        }
        if step + 100 > steps {
            let s = link.and_then(|l| l.solution());
            let tangent = s.map_or(Vector3::repeat(f64::NAN), |s| s.tip.rotation * Vector3::z());
            for p in s
                .iter()
                .flat_map(|s| [s.shape[0], Point3::from(s.tip.translation.vector)])
            {
                largest_coordinate = largest_coordinate.max(p.coords.amax());
            }
            vectors.push(f);
            tangents.push(tangent);
            across.push((f - tangent * tangent.dot(&f)).norm());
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
    let (_, transverse_swing) = stats(&across);
    let magnitudes: Vec<f64> = vectors.iter().map(|f| f.norm()).collect();
    let (_, last_swing) = stats(&magnitudes);
    let mean = vectors.iter().sum::<Vector3<f64>>() / vectors.len() as f64;
    let weight_error = (mean - Vector3::z() * weight).norm() / weight;
    let t = (tangents.iter().sum::<Vector3<f64>>() / tangents.len() as f64).normalize();
    let d = mean - Vector3::z() * weight;
    let axial_bias = t.dot(&d).abs();
    let weight_error_across = (d - t * t.dot(&d)).norm() / weight;
    let axial_noise = rods.by_name("forearm").map_or(f64::NAN, |l| {
        let r = &l.desc.rod;
        r.material.youngs_modulus * r.section.area / r.length
    }) * f64::from(f32::EPSILON)
        * largest_coordinate;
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
        transverse_swing,
        last_swing,
        weight_error,
        weight_error_across,
        axial_bias,
        axial_noise,
    })
}
