//! Motion judged the way a dynamics person would (issue 17, "What it must show"), on the
//! scenes of `examples/scenes/motion.rs`, each against a closed form that knows nothing of
//! the coupling: a payload ringing on a massless cantilever, a payload spun on a rod, two
//! free bodies falling on a heavy rod (an elbow held at its limit beside a rod: `large_steps`);
//! and the rod's own mass: its lumping into the end bodies and its first natural frequency.
//!
//! The spinner's payload is a condensed rider (`Riders::Condensed`; more of its claims in
//! `riders.rs`).
#![cfg(feature = "urdf")]

#[path = "../../examples/scenes/motion.rs"]
pub(crate) mod scenes;

use std::f64::consts::{PI, TAU};

use nalgebra::Vector3;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};
use scenes::{fall, ring_down, spinner, Ring, RingReference, G};

/// The ring-down's measurement itself, on a known signal sampled as the scene is at 60 Hz:
/// x = e^(−ζω₀t) cos(ω_d t), f = ω_d/2π = 4.19 Hz, ζ = 0 and 0.01, 3 s. Linear
/// interpolation puts a crossing of a sinusoid within h·(ω h)²/12 ≈ 2.6e-4 s (the sine's
/// curvature vanishes there), so f over 11 periods is good to 2·2.6e-4/2.6 s ≈ 2e-4; a
/// sampled peak is low by at most 1 − cos(ωh/2) ≤ (ωh)²/8 = 2.4 %, which over 10 peak ratios
/// moves the geometric mean by at most 2.4 %/10: 5e-3 covers both.
#[test]
fn the_ring_measurement_recovers_a_known_decaying_sinusoid() {
    let (f, h) = (4.19, 1.0 / 60.0);
    for zeta in [0.0, 0.01] {
        let w0 = TAU * f / (1.0f64 - zeta * zeta).sqrt();
        let samples: Vec<(f64, f64)> = (1..=180)
            .map(|k| {
                let t = k as f64 * h;
                (t, (-zeta * w0 * t).exp() * (TAU * f * t).cos())
            })
            .collect();
        let ring = Ring::measure(&samples, 0.0, 1.0 / f);
        let kept = (-TAU * zeta / (1.0f64 - zeta * zeta).sqrt()).exp();
        assert!(ring.periods >= 10, "{ring:?}");
        assert!(
            ((ring.frequency - f) / f).abs() < 1e-3,
            "ζ = {zeta}: {ring:?}"
        );
        assert!(
            (ring.amplitude_ratio - kept).abs() < 5e-3,
            "ζ = {zeta}: {ring:?} against {kept}"
        );
        // x starts at +1 (the straight rod, above the sag level) and swings to −1·e^(−ζπ)
        assert!(
            (ring.first_overshoot - (-zeta * PI).exp()).abs() < 0.03,
            "{ring:?}"
        );
    }
}

/// The ring-down's reference, the small root of the quadratic in ω², is the lower
/// eigenfrequency of K q = ω² M q computed another way: the symmetric eigenvalues of
/// M^(−½) K M^(−½) (nalgebra), with K the inverse of the cantilever's tip compliance
/// (1/EI)·[[L³/3, L²/2], [L²/2, L]] (inverted numerically, not the closed form), for the
/// scene's payload and for one with ten thousand times its inertia (where the root is far
/// from the point mass's).
#[test]
fn the_ring_reference_is_the_lower_eigenfrequency_of_the_tip_stiffness_and_payload() {
    let (length, section) = (0.4f64, Section::circle(3e-3));
    let ei = 70e9 * section.iyy;
    for (mass, inertia) in [(0.3f64, 1.08e-4f64), (0.3, 1.08)] {
        let compliance = nalgebra::Matrix2::new(
            length.powi(3) / 3.0,
            length * length / 2.0,
            length * length / 2.0,
            length,
        ) / ei;
        let k = compliance.try_inverse().expect("invertible");
        let s = nalgebra::Matrix2::new(1.0 / mass.sqrt(), 0.0, 0.0, 1.0 / f64::sqrt(inertia));
        let eig = (s * k * s).symmetric_eigen().eigenvalues;
        let lower = eig.min().sqrt() / TAU;
        let r = RingReference::new(mass, inertia, length, ei);
        assert!(
            ((r.frequency - lower) / lower).abs() < 1e-10,
            "{r:?} against {lower}"
        );
        assert!(r.frequency < r.point_mass_frequency);
    }
    // the scene's payload: 4.1876 Hz, 0.25 % below the point mass's 4.1982 Hz
    let r = RingReference::new(0.3, 1.08e-4, length, ei);
    assert!((r.frequency - 4.1876).abs() < 1e-4, "{r:?}");
}

/// Issue 17: released from the straight rod, the payload rings at the massless rod's
/// two-degree-of-freedom frequency (`RingReference`: 4.1876 Hz) within 3 % and keeps ≥ 0.9
/// of its amplitude per period (nothing is declared to dissipate), at 1/60 and 1/240 with
/// `rodchain simulate`'s 32 × 8. The reference's own error: the sag is 3.5 % of L, so the
/// geometric nonlinearity moves f by O((δ/L)²) ~ 1e-3, and rapier's integrator at 32
/// substeps by O((ωh)²) ~ 2e-4: far inside 3 %; the generalised-α step the payload is stepped
/// by (it hangs on the rod alone) lowers f by (ωh)²/12-like terms, 1.9 % at 1/60 (measured),
/// and keeps 0.996 of the amplitude a period. At rapier's default 4 × 1 as at 32 × 8. (The
/// motor springs, which carried the payload before, let it settle without one overshoot.)
#[test]
fn a_payload_on_a_cantilever_rings_at_the_massless_rod_frequency() {
    for (dt, substeps, sweeps) in [(1.0 / 60.0, 4, 1), (1.0 / 60.0, 32, 8), (1.0 / 240.0, 4, 1)] {
        let r = ring_down(dt, substeps, sweeps, 3.0).expect("the scene loads");
        let error = (r.frequency - r.reference.frequency) / r.reference.frequency;
        assert!(error.abs() <= 0.03, "dt = {dt}: {r:?}");
        assert!(r.amplitude_ratio >= 0.9, "dt = {dt}: {r:?}");
        assert_eq!(r.failed, 0, "dt = {dt}: {r:?}");
    }
}

/// Issue 17: in steady rotation at 1/60 (1 rev/s and 20 rad/s), the rod's force on the
/// payload is m ω² r inwards and m g upwards within 2 %, its tangential part and the motor's
/// torque (as a force at the payload, τ/r) within 2 % of the radial force. The reference is
/// Newton's law for the payload's measured orbit (ω and r averaged over the last second;
/// the payload's residual swing on the rod averages out over it to far below 2 %). The
/// springs' coupling (`Riders::Springs`) read radial +1100 % and −65 %, tangential 67 % and
/// 31 % there; the condensed rider 6e-5 and below (`tests/engine/riders.rs` at 4 × 1).
#[test]
fn a_spun_payload_feels_its_centripetal_force_and_weight() {
    for target in [TAU, 20.0] {
        let s = spinner(1.0 / 60.0, 32, 8, target, 2.0, 6.0).expect("the scene loads");
        assert!((s.omega - target).abs() < 0.02 * target, "{s:?}");
        assert!(s.radial_error().abs() <= 0.02, "{s:?}");
        assert!(s.vertical_error().abs() <= 0.02, "{s:?}");
        assert!(s.tangential_error().abs() <= 0.02, "{s:?}");
        assert!(s.torque_error().abs() <= 0.02, "{s:?}");
    }
}

/// Issue 17: two free bodies joined by a heavy rod (its mass 0.79 of theirs), dropped
/// without joints, fall together at g. Without the rod's mass the rod's weight alone would
/// pull them down at g (1 + 0.79) = 17.6 m/s². The lumping is exact for the translation, so
/// the mean acceleration is g to f32 (the velocities' ulp at 10 m/s is 1e-6 of them); each
/// body's own is within 1e-3 (the rod's weight is shared between its ends by its statics as
/// the bodies turn, by a fraction of the order of the turn below). The bodies turn by at most
/// twice what lumping leaves in free fall, θ = wL³/(48EI) = 1.3e-4 rad (each body), and
/// twice that between them (`Fall::turn_bound`: the lumps' d'Alembert forces on their arms
/// of L/4 against the rod's end moments; measured 1.6e-4 and 3.1e-4); their distance changes by
/// less than 1e-6 m (the sag's chord shortening, (5e-5 m)²/L, and f32 noise of 3e-8 m).
#[test]
fn two_bodies_on_a_heavy_rod_fall_together_at_g() {
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let f = fall(dt, 32, 8, 1.0, true).expect("the scene builds");
        assert!(f.mass_ratio > 0.5, "the rod is not heavy: {f:?}");
        let mean = 0.5 * (f.accelerations[0] + f.accelerations[1]);
        assert!(((mean - G) / G).abs() < 1e-4, "dt = {dt}: {f:?}");
        for a in f.accelerations {
            assert!(((a - G) / G).abs() < 1e-3, "dt = {dt}: {f:?}");
        }
        assert!(f.rotation <= 2.0 * f.turn_bound, "dt = {dt}: {f:?}");
        assert!(
            f.relative_rotation <= 4.0 * f.turn_bound,
            "dt = {dt}: {f:?}"
        );
        assert!(f.separation_change < 1e-6, "dt = {dt}: {f:?}");
        assert_eq!(f.failed, 0, "dt = {dt}: {f:?}");
    }
}

fn ball(w: &mut PhysicsWorld, x: f32) -> rapier3d::prelude::RigidBodyHandle {
    w.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(x, 0.0, 0.0)),
        ColliderBuilder::ball(0.02).mass(0.1),
    )
    .0
}

/// The lumping puts the two halves of the straight rod into its end bodies: together they
/// are the rod, so the bodies' total mass grows by ρAL, their common centre of mass moves
/// to where the rod's is, and each body's inertia about its new centre is its ball's
/// (2/5 m r²) plus the half rod's (μℓ³/12 transverse, ℓ = L/2) with both carried there by
/// the parallel-axis theorem, to f32 rounding (1e-6 relative). Removing the rod gives the
/// bodies their own mass back; a free tip puts the whole rod on its base, at its middle.
#[test]
fn the_rod_mass_is_lumped_into_its_end_bodies_as_its_two_halves() {
    let mut w = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -G as f32),
        ..PhysicsWorld::default()
    };
    let length = 0.4;
    let (a, b) = (ball(&mut w, 0.0), ball(&mut w, length as f32));
    let rod = Rod::new(length, Section::circle(4e-3), Material::STEEL);
    let mu = rod.material.density * rod.section.area;
    let base_frame = rapier3d::prelude::Pose::from_parts(
        Vector::ZERO,
        rapier3d::prelude::Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
    );
    let mut rods = Rods::new();
    let handle = rods
        .insert(
            &mut w,
            RodLinkBuilder::clamp(rod, a, b).base_frame(base_frame),
        )
        .expect("inserts");
    let (half, m_ball, r_ball) = (mu * length / 2.0, 0.1, 0.02);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * y.abs().max(1e-12);
    for (h, x_ball, x_half) in [(a, 0.0, length / 4.0), (b, length, 0.75 * length)] {
        let body = &w.bodies[h];
        let mass = f64::from(body.mass());
        assert!(close(mass, m_ball + half), "mass {mass}");
        let com = vector_to_na(body.center_of_mass());
        let x = (m_ball * x_ball + half * x_half) / (m_ball + half);
        assert!((com - Vector3::new(x, 0.0, 0.0)).norm() < 1e-6, "{com}");
        let inertia = body
            .mass_properties()
            .local_mprops
            .reconstruct_inertia_matrix();
        let expected = 0.4 * m_ball * r_ball * r_ball
            + m_ball * (x_ball - x).powi(2)
            + mu * (length / 2.0).powi(3) / 12.0
            + rod.material.density * rod.section.iyy * length / 2.0
            + half * (x_half - x).powi(2);
        // about y (transverse to the rod, which runs along x); the body's frame is the world's
        assert!(
            close(f64::from(inertia.y_axis.y), expected),
            "{inertia:?} against {expected}"
        );
    }
    rods.remove(&mut w, handle).expect("removes");
    for h in [a, b] {
        assert!(close(f64::from(w.bodies[h].mass()), m_ball));
    }
    // a free tip: all of it on the base, at the straight rod's middle
    rods.insert(&mut w, RodLinkBuilder::free(rod, a).base_frame(base_frame))
        .expect("inserts");
    let body = &w.bodies[a];
    assert!(close(f64::from(body.mass()), m_ball + 2.0 * half));
    let x = 2.0 * half * length / 2.0 / (m_ball + 2.0 * half);
    assert!((vector_to_na(body.center_of_mass()) - Vector3::new(x, 0.0, 0.0)).norm() < 1e-6);
}

/// A URDF body's own `<inertial>` is kept under the lump: the flexible arm's payload weighs
/// its 0.5 kg plus half of the 30.5 g forearm tube, and its statics (the motors against
/// `static_joint_effort`) do not count the lump's weight twice (the shipped arm's envelope in
/// `tests/engine/moving_bodies.rs` checks the settled torques).
#[test]
fn a_urdf_body_keeps_its_own_inertial_under_the_lump() {
    let (w, rods, scene) =
        scenes::load_scene("flexible_arm.urdf", 1.0 / 60.0, 32, 8).expect("the shipped arm loads");
    let rod = rods.by_name("forearm").expect("forearm").desc.rod;
    let tube = rod.material.density * rod.section.area * rod.length;
    let payload = f64::from(w.bodies[scene.links["payload"]].mass());
    assert!(
        (payload - (0.5 + tube / 2.0)).abs() < 1e-6,
        "{payload} kg, tube {tube} kg"
    );
}

/// Bisection for a root of `f` in (lo, hi), where it changes sign, to 1e-15.
fn root(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) * f(hi) < 0.0, "no sign change in ({lo}, {hi})");
    while hi - lo > 1e-15 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ω₁ = (β₁L)² √(EI/(ρAL⁴)) with β₁L the first root of each end condition's frequency
/// equation, found here by bisection from the equations themselves (Euler–Bernoulli):
/// cantilever 1 + cos x cosh x = 0, clamped–clamped cos x cosh x = 1, clamped–pinned
/// tan x = tanh x; and the quasi-static ratio of a rod at rest is 0, of a massless rod 0.
#[test]
fn the_first_natural_frequency_is_the_euler_bernoulli_root() {
    let mut w = PhysicsWorld::default();
    let fixed = w.insert_body(RigidBodyBuilder::fixed().rotation(Vector::new(
        0.0,
        std::f32::consts::FRAC_PI_2,
        0.0,
    )));
    let tip = ball(&mut w, 0.5);
    let rod = Rod::new(0.5, Section::circle(2e-3), Material::STEEL);
    let scale = (rod.bending_stiffness_y()
        / (rod.material.density * rod.section.area * rod.length.powi(4)))
    .sqrt();
    let free = root(|x| 1.0 + x.cos() * x.cosh(), 1.0, 3.0);
    let clamped = root(|x| x.cos() * x.cosh() - 1.0, 4.0, 5.0);
    let pinned = root(|x| x.tan() - x.tanh(), 3.2, 4.6);
    let mut rods = Rods::new();
    let cases = [
        (RodLinkBuilder::free(rod, fixed).name("free"), free),
        (
            RodLinkBuilder::clamp(rod, fixed, tip).name("clamped"),
            clamped,
        ),
        (RodLinkBuilder::pin(rod, fixed, tip).name("pinned"), pinned),
    ];
    for (builder, beta) in cases {
        let h = rods.insert(&mut w, builder).expect("inserts");
        let omega = rods.get(h).expect("link").first_natural_frequency();
        let expected = beta * beta * scale;
        assert!(
            ((omega - expected) / expected).abs() < 1e-12,
            "{omega} against {expected}"
        );
        rods.remove(&mut w, h);
    }
    let massless = Rod::new(
        0.5,
        Section::circle(2e-3),
        Material {
            density: 0.0,
            ..Material::STEEL
        },
    );
    let h = rods
        .insert(&mut w, RodLinkBuilder::free(massless, fixed))
        .expect("inserts");
    rods.step(&mut w);
    let link = rods.get(h).expect("link");
    assert!(link.first_natural_frequency().is_infinite());
    assert_eq!(link.quasi_static.ratio(), 0.0);
}

/// The quasi-static check reads the ends' motion: a free-tip rod on a body turning at
/// ω = 30 rad/s (no gravity, before any step) reports rate = |ω| (f32 of the body's angular
/// velocity: 1e-6) and the ratio rate/ω₁; its acceleration is 0 at the first update.
#[test]
fn the_quasi_static_ratio_is_the_ends_motion_rate_over_the_first_frequency() {
    let mut w = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    let spun = w
        .insert(
            RigidBodyBuilder::dynamic().angvel(Vector::new(0.0, 30.0, 0.0)),
            ColliderBuilder::ball(0.05).mass(1.0),
        )
        .0;
    let rod = Rod::new(0.5, Section::circle(2e-3), Material::STEEL);
    let mut rods = Rods::new();
    let h = rods
        .insert(&mut w, RodLinkBuilder::free(rod, spun))
        .expect("inserts");
    let report = rods.update(&mut w);
    let link = rods.get(h).expect("link");
    let q = link.quasi_static;
    assert!((q.rate - 30.0).abs() < 30.0 * 1e-6, "{q:?}");
    assert_eq!(q.acceleration, 0.0, "{q:?}");
    let omega1 = link.first_natural_frequency();
    assert!(
        (q.ratio() - 30.0 / omega1).abs() < 1e-6 * q.ratio(),
        "{q:?}"
    );
    assert_eq!(report.quasi_static_ratio, q.ratio());
}

/// `rodchain simulate`'s summary names each rod's largest quasi-static ratio and its first
/// natural frequency: for the ring-down's rod, clamped to its payload, f₁ = 4.7300² ·
/// √(EI/(ρAL⁴)) / 2π = 169.98 Hz (aluminium, r = 3 mm, L = 0.4 m).
#[test]
fn simulate_reports_the_quasi_static_ratio_and_the_first_frequency() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ring_down.urdf");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["simulate", file, "--steps", "30"])
        .output()
        .expect("the rodchain binary runs");
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    assert!(out.status.success(), "{stderr}");
    let section = Section::circle(3e-3);
    let f1 = 4.730_040_744_862_704f64.powi(2)
        * (70e9 * section.iyy / (2700.0 * section.area * 0.4f64.powi(4))).sqrt()
        / TAU;
    assert!((f1 - 169.98).abs() < 0.01, "{f1}");
    assert!(
        stderr.contains(&format!("f₁ = {f1:.4} Hz")),
        "{stderr}\nexpected f₁ = {f1:.4} Hz"
    );
    assert!(
        stderr.contains("the largest quasi-static ratio in any substep"),
        "{stderr}"
    );
}

/// Two rods lumped into one body whose own mass is rapier's `additional_mass` (a mass that
/// rapier spreads over the colliders' shape): its mass is its own plus both halves, each
/// counted once, and removing the rods, in either order, gives it its own back (to f32).
#[test]
fn two_rods_on_one_body_with_its_own_additional_mass_are_each_counted_once() {
    let mut w = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -G as f32),
        ..PhysicsWorld::default()
    };
    let hub = w
        .insert(
            RigidBodyBuilder::dynamic().additional_mass(0.5),
            ColliderBuilder::ball(0.02).density(0.0),
        )
        .0;
    let (left, right) = (ball(&mut w, -0.4), ball(&mut w, 0.4));
    let rod = Rod::new(0.4, Section::circle(4e-3), Material::STEEL);
    let half = rod.material.density * rod.section.area * rod.length / 2.0;
    let along = |angle: f32| {
        rapier3d::prelude::Pose::from_parts(
            Vector::ZERO,
            rapier3d::prelude::Rotation::from_rotation_y(angle),
        )
    };
    let mut rods = Rods::new();
    let a = rods
        .insert(
            &mut w,
            RodLinkBuilder::clamp(rod, hub, right).base_frame(along(std::f32::consts::FRAC_PI_2)),
        )
        .expect("inserts");
    let b = rods
        .insert(
            &mut w,
            RodLinkBuilder::clamp(rod, hub, left).base_frame(along(-std::f32::consts::FRAC_PI_2)),
        )
        .expect("inserts");
    let mass = |w: &PhysicsWorld| f64::from(w.bodies[hub].mass());
    assert!(
        (mass(&w) - (0.5 + 2.0 * half)).abs() < 1e-6,
        "{} kg",
        mass(&w)
    );
    // the two halves sit symmetrically: the hub's centre of mass stays at its centre
    assert!(vector_to_na(w.bodies[hub].center_of_mass()).norm() < 1e-6);
    let own = rods.own_mass(&w, hub).expect("the hub");
    assert!(
        (own.0 - 0.5).abs() < 1e-6 && own.1.coords.norm() < 1e-6,
        "{own:?}"
    );
    rods.remove(&mut w, a).expect("removes");
    assert!((mass(&w) - (0.5 + half)).abs() < 1e-6, "{} kg", mass(&w));
    rods.remove(&mut w, b).expect("removes");
    assert!((mass(&w) - 0.5).abs() < 1e-6, "{} kg", mass(&w));
}
