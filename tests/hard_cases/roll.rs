//! A round rod's section axes turned about its own axis (issue 18, "Robustness"): the base
//! frame B → B·R_z(ψ) and a held tip's axes with it, which changes nothing physical, must
//! change neither the answer (the same equilibrium, its tip frame turned by R_z(ψ) about
//! its own axis) nor the way to it (iterations within ±20 % of ψ = 0's), in every spatial
//! model.
//!
//! Before `solve::roll` the offset arch below converged in 61 iterations at ψ = 0 and ended
//! `unstable` after 364–381 at every ψ from 15° to 90° (the planar twin and the restarts'
//! quarter turns are keyed to B's x–z plane); the leaning column took 7 iterations at 0°
//! and 314 at every other roll in the thin-extensible model.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, Solution, SolveParams, TipCondition};

use super::shortening::clamped_elastica;

const MODELS: [ElementModel; 3] = [
    ElementModel::Thin,
    ElementModel::ThinExtensible,
    ElementModel::Full,
];

/// The rolls tried \[degrees\].
const ROLLS: [f64; 7] = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0];

fn round_rod(density: f64) -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density,
        },
    }
}

fn rz(psi: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
}

/// One problem, unrolled (ψ = 0), by its tip condition in W.
struct Case {
    name: &'static str,
    rod: Rod,
    segments: usize,
    gravity: Vector3<f64>,
    tip: TipCondition,
    /// Whether the problem is symmetric under the reflection y → −y of W (the arch across
    /// its offset bulges to +y or −y, equally): either image is then the answer, rounding
    /// choosing.
    mirrored: bool,
}

impl Case {
    /// The problem with B turned by ψ about its z axis, and a clamped tip's axes with it;
    /// loads, pins and gravity stay in W.
    fn rolled(&self, model: ElementModel, psi: f64) -> Problem {
        let tip = match self.tip {
            TipCondition::Pose(pose) => TipCondition::Pose(Isometry3::from_parts(
                pose.translation,
                pose.rotation * UnitQuaternion::from_rotation_matrix(&rz(psi)),
            )),
            other => other,
        };
        Problem {
            world_from_base: Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_rotation_matrix(&rz(psi)),
            ),
            gravity: self.gravity,
            ..Problem::new(self.rod, model, self.segments, tip)
        }
    }
}

fn cases() -> Vec<Case> {
    let ei = round_rod(0.0).bending_stiffness_y();
    let pose = |p: Vector3<f64>, phi: Vector3<f64>| {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_scaled_axis(phi),
        ))
    };
    let load = |f: Vector3<f64>, m: Vector3<f64>| TipCondition::Load {
        wrench: Wrench::new(m, f),
        frame: LoadFrame::World,
    };
    vec![
        Case {
            name: "clamped at 0.7·L, 1 cm offset",
            rod: round_rod(0.0),
            segments: 60,
            gravity: Vector3::zeros(),
            tip: pose(Vector3::new(0.01, 0.0, 0.7), Vector3::zeros()),
            mirrored: true,
        },
        Case {
            name: "column 2·P_cr leaning 1e-4",
            rod: round_rod(0.0),
            segments: 50,
            gravity: Vector3::zeros(),
            tip: load(
                Vector3::new(1e-4 * ei, 0.0, -2.0 * 2.4674 * ei),
                Vector3::zeros(),
            ),
            mirrored: false,
        },
        Case {
            name: "spatial clamp",
            rod: round_rod(0.0),
            segments: 50,
            gravity: Vector3::zeros(),
            tip: pose(Vector3::new(0.3, 0.2, 0.6), Vector3::new(0.4, -1.2, 0.8)),
            mirrored: false,
        },
        Case {
            name: "dead force and couple",
            rod: round_rod(0.0),
            segments: 50,
            gravity: Vector3::zeros(),
            tip: load(
                Vector3::new(10.0, 3.0, -5.0) * ei,
                Vector3::new(2.0, -1.0, 3.0) * ei,
            ),
            mirrored: false,
        },
        Case {
            name: "heavy rod pinned at its tip",
            rod: round_rod(1900.0),
            segments: 50,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            tip: TipCondition::Pin(Vector3::new(0.5, 0.2, 0.5)),
            mirrored: false,
        },
    ]
}

fn solved(case: &Case, model: ElementModel, degrees: f64) -> Solution {
    solve(
        &case.rolled(model, degrees.to_radians()),
        &SolveParams::default(),
        None,
    )
    .unwrap_or_else(|e| panic!("{}, {model}, roll {degrees}°: {e}", case.name))
}

/// Every case, every spatial model, every roll from 0 to 90°: converged, iterations within
/// ±20 % of the unrolled solve's, and the same equilibrium: the centreline and the tip
/// wrench in W, and the tip frame turned by R_z(ψ) about its own axis. The rolled solve
/// takes the same way as the unrolled one (its canonical form is the same to the rounding
/// of the input's rotations, ~1e-16), so the answers agree, the arch's up to its mirror
/// image, to that rounding amplified by the problem's conditioning, not to a discretisation
/// error: 1e-10·L, 1e-10 rad and 1e-10 of the tip wrench bound it (measured: ≤ 5e-14·L,
/// 1.2e-13 and 2.3e-14; the iterations are the same at every roll).
/// The arch's compression is also checked against the clamped elastica (1 %, its n = 60
/// discretisation error measured at 9e-4 in `shortening.rs`).
#[test]
fn a_round_rod_solves_the_same_whatever_the_roll_of_its_section() {
    for case in cases() {
        for model in MODELS {
            let unrolled = solved(&case, model, 0.0);
            let i0 = unrolled.report.iterations as f64;
            let scale = unrolled.tip_wrench.force.norm() + unrolled.tip_wrench.moment.norm();
            for degrees in &ROLLS[1..] {
                let what = format!("{}, {model}, roll {degrees}°", case.name);
                let s = solved(&case, model, *degrees);
                let i = s.report.iterations as f64;
                println!("{what}: {i} iterations ({i0} unrolled)");
                assert!(
                    (i - i0).abs() <= 0.2 * i0,
                    "{what}: {i} iterations against {i0} unrolled"
                );
                // the reflection y → −y of W: points (x, −y, z), forces likewise, moments
                // (axial vectors) (−m_x, m_y, −m_z)
                let flip = |v: &Vector3<f64>, axial: bool| {
                    let r = Vector3::new(v.x, -v.y, v.z);
                    if axial {
                        -r
                    } else {
                        r
                    }
                };
                let off = |flipped: bool| {
                    let shape = s
                        .shape
                        .iter()
                        .zip(&unrolled.shape)
                        .map(|(a, b)| {
                            let b = if flipped {
                                flip(&b.coords, false)
                            } else {
                                b.coords
                            };
                            (a.coords - b).norm()
                        })
                        .fold(0.0, f64::max);
                    let (f, m) = (&unrolled.tip_wrench.force, &unrolled.tip_wrench.moment);
                    let (f, m) = if flipped {
                        (flip(f, false), flip(m, true))
                    } else {
                        (*f, *m)
                    };
                    let wrench = (s.tip_wrench.force - f).norm() + (s.tip_wrench.moment - m).norm();
                    (shape, wrench)
                };
                let (shape, wrench) = match (off(false), case.mirrored) {
                    (direct, true) if off(true).0 < direct.0 => off(true),
                    (direct, _) => direct,
                };
                assert!(
                    shape < 1e-10 * case.rod.length,
                    "{what}: shape off by {shape}"
                );
                let expected: Matrix3<f64> = unrolled.tip.rotation.to_rotation_matrix().matrix()
                    * rz(degrees.to_radians()).matrix();
                let turn = (s.tip.rotation.to_rotation_matrix().matrix() - expected).norm();
                assert!(turn < 1e-10, "{what}: tip frame off by {turn}");
                assert!(wrench < 1e-10 * scale, "{what}: tip wrench off by {wrench}");
            }
            if case.name.starts_with("clamped at 0.7") {
                let (p, _, _) = clamped_elastica(case.rod.bending_stiffness_y(), 0.7);
                let force = -unrolled.tip_wrench.force.z;
                assert!(
                    (force - p).abs() < 1e-2 * p,
                    "{}, {model}: compression {force} against the elastica's {p}",
                    case.name
                );
            }
        }
    }
}
