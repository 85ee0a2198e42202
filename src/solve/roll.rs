//! A round rod's roll about its own axis, taken out of the way from the straight rod
//! (`docs/solver.md` §5.6).
//!
//! For a section whose principal stiffnesses are equal (EI_x = EI_y, and for the `full`
//! model GA_x = GA_y: a circle, a tube), turning the base frame's x and y axes about the
//! rod's axis by ψ, B → B·R_z(ψ), and the held tip's axes with them, changes nothing
//! physical; only the components of the problem in B turn, v → R_z(ψ)ᵀv. The way from the
//! straight rod is not so indifferent: the planar twin applies only when the problem lies
//! in B's x–z plane, and the descent's smooth starts, the restarts' quarter turns and the
//! arithmetic itself are keyed to B's axes. Measured on the round rod clamped at 0.7·L
//! with a 1 cm offset (`tests/hard_cases/roll.rs`): 61 iterations with the offset along x,
//! `unstable` after 400 or `diverged` at every other roll from 15° to 90°.
//!
//! So the cold path solves the problem *rolled to its canonical roll*: the one that puts a
//! direction of the problem's own, d = [`transverse`], on B's +x axis. d turns with the
//! problem (d(R_z(ψ)ᵀ·problem) = R_z(ψ)ᵀ d), so every roll of the problem has the same
//! canonical form (to rounding), and an in-plane problem lands in B's x–z plane whatever
//! its plane. The state found is turned back by [`turned`] (each element frame
//! R → R_z R R_zᵀ, the reaction R_z w), an equilibrium of the given problem with the same
//! energy and the same Hessian eigenvalues (the congruence is orthogonal).

use nalgebra::{Rotation3, Vector2, Vector3};

use super::report::State;
use super::stability::turned;
use super::system::{Kind, System, Target};

/// How far from isotropic a section may be (relative) and still be rolled, and how small
/// a transverse part (relative to its vector, or to L for a position) counts as none: the
/// rounding of the input's own rotations is ~1e-16.
const TOL: f64 = 1e-12;

/// A system rolled to its canonical roll, and the angle ψ that turns its states back.
pub(crate) struct Rolled {
    /// The problem in the rolled base frame B·R_z(ψ).
    pub(crate) system: System,
    /// ψ \[rad\].
    pub(crate) angle: f64,
}

impl Rolled {
    /// A state of the rolled system as a state of the given one (turned by ψ about B's z).
    pub(crate) fn back(&self, state: &State) -> State {
        turned(&self.system, state, self.angle)
    }
}

/// Whether turning the section about the rod's axis is a symmetry of the chain.
fn isotropic(system: &System) -> bool {
    let rod = &system.rod;
    let (ex, ey) = (rod.bending_stiffness_x(), rod.bending_stiffness_y());
    // the full model's two shear stiffnesses are κGA both (`Rod::shear_stiffness`): equal
    !system.model.is_planar() && (ex - ey).abs() <= TOL * ex.max(ey)
}

/// The transverse part (x, y in B) of v, if it is more than `TOL` of `scale`.
fn across(v: &Vector3<f64>, scale: f64) -> Option<Vector2<f64>> {
    let d = Vector2::new(v.x, v.y);
    (d.norm() > TOL * scale && d.norm() > 0.0).then_some(d)
}

/// The direction in which a moment (or rotation vector) m about a transverse axis bends
/// the rod: m × e_z = (m_y, −m_x).
fn bent_by(m: &Vector3<f64>) -> Option<Vector2<f64>> {
    across(m, m.norm()).map(|d| Vector2::new(d.y, -d.x))
}

/// A direction across the rod's axis that the problem itself defines, in B: the first of
/// the held tip's position, the dead tip force, the follower force, gravity, the direction
/// the dead or follower couple bends the rod, and that of the held tip's rotation (its
/// rotation vector) that has a transverse part. Each turns with the problem; a problem in
/// a plane through the axis has every one of them in that plane. `None`: everything is
/// along the axis (the problem is itself symmetric under the roll).
pub(crate) fn transverse(system: &System) -> Option<Vector2<f64>> {
    let l = &system.loads;
    let target = match system.kind {
        Kind::Pose(t) | Kind::Guide { target: t, .. } => Some(t),
        _ => None,
    };
    let position = match system.kind {
        Kind::Pin(p) => Some(p),
        _ => target.map(|t| t.position),
    };
    let rotation = target.map(|t| {
        t.rotation_vector
            .unwrap_or_else(|| Rotation3::from_matrix_unchecked(t.rotation).scaled_axis())
    });
    position
        .and_then(|p| across(&p, system.rod.length))
        .or_else(|| across(&l.tip_force, l.tip_force.norm()))
        .or_else(|| across(&l.follower.force, l.follower.force.norm()))
        .or_else(|| across(&l.gravity, l.gravity.norm()))
        .or_else(|| bent_by(&l.tip_couple))
        .or_else(|| bent_by(&l.follower.moment))
        .or_else(|| rotation.and_then(|phi| bent_by(&phi)))
}

/// The system rolled by ψ: every vector v in B becomes R_z(ψ)ᵀv and a held tip's rotation
/// R_z(ψ)ᵀ R R_z(ψ) (its section axes turned with the base's).
fn rolled(system: &System, angle: f64) -> System {
    let back = *Rotation3::from_axis_angle(&Vector3::z_axis(), -angle).matrix();
    let turn = |v: Vector3<f64>| back * v;
    let target = |t: Target| Target {
        rotation: back * t.rotation * back.transpose(),
        position: turn(t.position),
        rotation_vector: t.rotation_vector.map(turn),
    };
    let mut out = system.clone();
    let l = &mut out.loads;
    l.tip_force = turn(l.tip_force);
    l.tip_couple = turn(l.tip_couple);
    l.gravity = turn(l.gravity);
    l.follower.force = turn(l.follower.force);
    l.follower.moment = turn(l.follower.moment);
    let (m, f) = (
        turn(l.spatial_wrench.fixed_rows::<3>(0).into_owned()),
        turn(l.spatial_wrench.fixed_rows::<3>(3).into_owned()),
    );
    l.spatial_wrench.fixed_rows_mut::<3>(0).copy_from(&m);
    l.spatial_wrench.fixed_rows_mut::<3>(3).copy_from(&f);
    out.kind = match system.kind {
        Kind::Load => Kind::Load,
        Kind::Pose(t) => Kind::Pose(target(t)),
        Kind::Pin(p) => Kind::Pin(turn(p)),
        Kind::Guide {
            target: t,
            total_length,
        } => Kind::Guide {
            target: target(t),
            total_length,
        },
    };
    out
}

/// The system at its canonical roll, when its section is isotropic, its target (if any) is
/// not given with its turns, the problem defines a direction across the axis
/// ([`transverse`]) and that direction is not already B's +x.
pub(crate) fn canonical(system: &System) -> Option<Rolled> {
    // a target given with its turns keeps its own way (`solve::turns`, quarter turns about
    // φ): rolled, the clamps twisted past Greenhill's load by 19.08 rad with a tilt of
    // 1e-5 rad, whose way took 330 of the 400 iterations, ended `unstable`
    let turned_target = matches!(
        system.kind,
        Kind::Pose(Target {
            rotation_vector: Some(_),
            ..
        })
    );
    if !isotropic(system) || turned_target {
        return None;
    }
    let d = transverse(system)?;
    let angle = d.y.atan2(d.x);
    if angle == 0.0 {
        return None;
    }
    Some(Rolled {
        system: rolled(system, angle),
        angle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::{ElementModel, Material, Rod, Section};
    use crate::solve::loads::Loads;
    use crate::solve::params::LinearSolver;

    fn system(kind: Kind, force: Vector3<f64>) -> System {
        System {
            rod: Rod::new(
                1.0,
                Section::circle(1e-3),
                Material {
                    youngs_modulus: 56e9,
                    shear_modulus: 21.5e9,
                    density: 0.0,
                },
            ),
            model: ElementModel::Thin,
            segments: 10,
            loads: Loads {
                tip_force: force,
                ..Loads::default()
            },
            kind,
            solver: LinearSolver::default(),
        }
    }

    /// Every roll of a problem has the same canonical form: rolling the rolled problem by
    /// its own canonical angle gives the canonical problem of the unrolled one.
    #[test]
    fn every_roll_has_one_canonical_form() {
        let r = Rotation3::from_euler_angles(0.3, -0.2, 0.7).into_inner();
        let target = Target {
            rotation: r,
            position: Vector3::new(0.1, 0.25, 0.8),
            rotation_vector: None,
        };
        let base = system(Kind::Pose(target), Vector3::new(0.0, 0.0, -1.0));
        let reference = canonical(&base).expect("a transverse position");
        for degrees in [15.0_f64, 45.0, 90.0, 170.0] {
            let psi = degrees.to_radians();
            // the problem with B turned by ψ: its vectors R_z(ψ)ᵀv, its rotation R_zᵀ R R_z
            let turned = rolled(&base, psi);
            let canon = canonical(&turned).expect("a transverse position");
            let Kind::Pose(a) = canon.system.kind else {
                panic!()
            };
            let Kind::Pose(b) = reference.system.kind else {
                panic!()
            };
            assert!((a.position - b.position).norm() < 1e-15, "{degrees}°");
            assert!((a.rotation - b.rotation).norm() < 1e-15, "{degrees}°");
            // the canonical position lies on +x
            assert!(a.position.y.abs() < 1e-15 && a.position.x > 0.0);
            // the angle back is the roll plus the reference's
            let expected = (reference.angle - psi + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            assert!((canon.angle - expected).abs() < 1e-14, "{degrees}°");
        }
    }

    /// A problem whose directions are all along the axis, or a section that is not round,
    /// is left as it is.
    #[test]
    fn axial_problems_and_strips_are_not_rolled() {
        let axial = system(Kind::Load, Vector3::new(0.0, 0.0, -1.0));
        assert!(transverse(&axial).is_none() && canonical(&axial).is_none());
        let mut strip = system(Kind::Load, Vector3::new(0.0, 1.0, 0.0));
        strip.rod.section = Section::general(1e-6, 1e-12, 4e-12, 1e-12);
        assert!(canonical(&strip).is_none());
        // a couple about x bends the rod towards −y
        let mut couple = system(Kind::Load, Vector3::zeros());
        couple.loads.tip_couple = Vector3::new(1.0, 0.0, 0.0);
        let d = transverse(&couple).unwrap();
        assert!((d - Vector2::new(0.0, -1.0)).norm() < 1e-15);
    }
}
