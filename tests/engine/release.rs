//! A body released from a bent rod, with no gravity: it rings when only the rod holds it
//! (stepped with the rod's exact stiffness), and a free pair keeps its momentum.
#![cfg(feature = "rapier")]

use std::f32::consts::FRAC_PI_2;

use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};

/// A body released from an S-bent rod, with no gravity, rings about the straight rod and
/// keeps its amplitude when the rod's other end is fixed (stepped with the rod's exact
/// stiffness: on the springs it crept to rest); between two free bodies (still on the
/// springs, `docs/coupling.md`) Newton's law on the pair holds: their total momentum, zero
/// at release, stays below 1e-4 of one body's. A 0.6 m aluminium rod (r = 2 mm, weightless)
/// between two 0.5 kg balls of 50 mm radius, one ball 10 mm aside (its chord shortened by
/// the S's 0.6·d²/L, so the rod starts unstretched). The gap across the rod swings about its
/// mean at 0.78 Hz (ωh ≈ 0.08 at 60 Hz) where the generalised-α rule (ρ∞ = 0.6) damps
/// O((ωh)³) a step: from the second 2 s to the last the swing may lose 5 % (measured: none).
#[test]
fn a_body_released_from_a_bent_rod_rings_and_a_free_pair_keeps_its_momentum() {
    use rapier3d::prelude::{Pose, RigidBodyType, Rotation};
    for (dt, fixed) in [
        (1.0_f64 / 60.0, true),
        (1.0 / 240.0, true),
        (1.0 / 60.0, false),
    ] {
        let mut w = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        w.integration_parameters.dt = dt as f32;
        let (length, mass, offset) = (0.6_f32, 0.5_f32, 0.01_f32);
        let body = |w: &mut PhysicsWorld, at: Vector| {
            w.insert(
                RigidBodyBuilder::dynamic().translation(at).can_sleep(false),
                ColliderBuilder::ball(0.05).mass(mass),
            )
            .0
        };
        let a = body(&mut w, Vector::ZERO);
        let chord = length - 0.6 * offset * offset / length;
        let b = body(&mut w, Vector::new(chord, offset, 0.0));
        if fixed {
            w.bodies[a].set_body_type(RigidBodyType::Fixed, true);
        }
        let rod = Rod::new(
            f64::from(length),
            Section::circle(2e-3),
            Material {
                youngs_modulus: 70e9,
                shear_modulus: 26e9,
                density: 0.0,
            },
        );
        let mut rods = Rods::new();
        // the free pair on the springs: a condensed rider (the default) does not vibrate on
        // its rod, so the pair would not move at all (`Riders`)
        rods.riders = rodchain::rapier::Riders::Springs;
        // the rod runs along a's +x; its tip is clamped to b where b is, along +x too
        let along_x = Pose::from_parts(Vector::ZERO, Rotation::from_rotation_y(FRAC_PI_2));
        rods.insert(
            &mut w,
            RodLinkBuilder::clamp(rod, a, b)
                .base_frame(along_x)
                .tip_frame(along_x)
                .segments(20),
        )
        .expect("the rod");
        let steps = (6.0 / dt).round() as usize;
        let (mut gaps, mut failed) = (Vec::with_capacity(steps), 0);
        let (mut momentum, mut speed): (f64, f64) = (0.0, 0.0);
        for _ in 0..steps {
            failed += rods.step(&mut w).failed;
            let (ya, yb) = (w.bodies[a].translation().y, w.bodies[b].translation().y);
            gaps.push(f64::from(yb - ya));
            let (va, vb) = (
                vector_to_na(w.bodies[a].linvel()),
                vector_to_na(w.bodies[b].linvel()),
            );
            momentum = momentum.max((va + vb).norm() * f64::from(mass));
            speed = speed.max(va.norm().max(vb.norm()));
        }
        let mean = gaps.iter().sum::<f64>() / steps as f64;
        let third = steps / 3;
        let swing = |s: &[f64]| s.iter().fold(0.0_f64, |m, g| m.max((g - mean).abs()));
        // from the second third on: the release also rings the ball's fast rotation, which
        // the rule damps within a period (ωh ≈ 1); the slow swing is what must last
        let (first, last) = (swing(&gaps[third..2 * third]), swing(&gaps[2 * third..]));
        let crossings = gaps
            .windows(2)
            .filter(|p| (p[0] - mean).signum() != (p[1] - mean).signum())
            .count();
        let what = format!(
            "dt = {dt}, fixed base {fixed}: {crossings} crossings, swing {first:.3e} → {last:.3e} m, momentum {momentum:.2e} of {:.2e}, {failed} failed steps",
            speed * f64::from(mass)
        );
        eprintln!("{what}");
        assert_eq!(failed, 0, "{what}");
        if fixed {
            // 0.78 Hz (3EI/L³ on 0.5 kg) over 6 s: 9 mean crossings
            assert!(crossings >= 8, "the body does not ring: {what}");
            assert!(last >= 0.95 * first, "{what}");
        } else {
            assert!(momentum < 1e-4 * speed * f64::from(mass), "{what}");
        }
    }
}
