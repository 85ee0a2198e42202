//! Clamped–clamped end shortening: the first buckled mode, from 0.999 to 0.3 of the length,
//! with and without a lateral offset and a twist, in every model.
//!
//! The rod is a strip (I_xx = 4 I_yy: it buckles in its x–z plane and is stiffer out of it).
//! A round rod's planar arch has a zero-energy family (the arch turned about the line
//! through both clamps, the cross-sections turned back about the tangent), so its 3-D
//! stability is marginal and not a fair test of a verdict.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, Problem, Solution, SolveParams, Stability, TipCondition};

use super::reference::brent;
use super::reference::elliptic::complete_agm;

const MODELS: [ElementModel; 4] = [
    ElementModel::Planar,
    ElementModel::PlanarExtensible,
    ElementModel::ThinExtensible,
    ElementModel::Full,
];

const CHORDS: [f64; 8] = [0.999, 0.99, 0.95, 0.9, 0.8, 0.7, 0.5, 0.3];

pub(super) fn strip() -> Rod {
    let i = PI * 1e-12 / 4.0;
    Rod {
        length: 1.0,
        section: Section::general(PI * 1e-6, 4.0 * i, i, 2.0 * i),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    }
}

/// The first clamped–clamped mode, an inflexional elastica of four quarter waves, each a
/// cantilever column of length L/4 (Frisch-Fay, *Flexible Bars*, ch. 2): with k = sin(α/2)
/// (α the slope at the inflection points), the chord is D = L(2E(k)/K(k) − 1), the
/// compressive force P = EI(4K(k)/L)², the clamp moment M = 2k√(EI·P) and the deflection at
/// the middle w = kL/K(k). Returns (P, M, w) for the chord `d`·L.
pub(super) fn clamped_elastica(ei: f64, d: f64) -> (f64, f64, f64) {
    let complete = |k: f64| complete_agm((1.0 - k * k).sqrt());
    let k = brent(
        |k| {
            let (kk, ek) = complete(k);
            2.0 * ek / kk - 1.0 - d
        },
        1e-9,
        0.9,
        1e-15,
        "clamped elastica modulus",
    )
    .expect("modulus");
    let (kk, _) = complete(k);
    let p = ei * (4.0 * kk).powi(2);
    (p, 2.0 * k * (ei * p).sqrt(), k / kk)
}

fn clamp_at(offset: f64, d: f64, twist: f64) -> TipCondition {
    if twist == 0.0 {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::new(offset, 0.0, d),
            UnitQuaternion::identity(),
        ))
    } else {
        TipCondition::TurnedPose {
            position: Vector3::new(offset, 0.0, d),
            rotation_vector: Vector3::new(0.0, 0.0, twist),
        }
    }
}

fn solved(model: ElementModel, tip: TipCondition, what: &str) -> Solution {
    let s = solve(
        &Problem::new(strip(), model, 60, tip),
        &SolveParams::default(),
        None,
    )
    .unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        matches!(s.report.stability, Stability::Stable { .. }),
        "{what}: {:?}",
        s.report.stability
    );
    s
}

/// Pure shortening, every model, from cold: the compressive force, the clamp moment and the
/// middle's deflection of the elastica, to the discretisation error (measured 9e-4, 2e-3 and
/// 1e-3 at n = 60, falling as 1/n²; shear adds 1e-3 to the force in `full`), plus, for the
/// extensible models, the share of the shortening taken by axial strain, P·L/(EA·ΔL) (1 % at
/// ΔL = 1e-3·L, which a model with extension takes as compression, not bending). Stable, in
/// at most 30 iterations.
#[test]
fn shortened_clamped_rods_buckle_into_the_first_clamped_elastica() {
    let rod = strip();
    let (ei, ea) = (rod.bending_stiffness_y(), rod.axial_stiffness());
    for d in CHORDS {
        let (p, m, w) = clamped_elastica(ei, d);
        for model in MODELS {
            let what = format!("chord {d}, {model}");
            let s = solved(model, clamp_at(0.0, d, 0.0), &what);
            let strain = if model.is_extensible() {
                p / (ea * (1.0 - d))
            } else {
                0.0
            };
            let (force, moment) = (-s.tip_wrench.force.z, s.tip_wrench.moment.norm());
            let middle = s.shape[30].x.abs();
            assert!(
                (force - p).abs() < 2.5e-3 * p,
                "{what}: force {force} vs {p}"
            );
            assert!(
                (moment - m).abs() < (4e-3 + strain) * m,
                "{what}: moment {moment} vs {m}"
            );
            assert!(
                (middle - w).abs() < (2e-3 + strain) * w,
                "{what}: middle {middle} vs {w}"
            );
            assert!(
                s.report.iterations <= 30,
                "{what}: {} iterations",
                s.report.iterations
            );
        }
    }
}

/// A 1 cm lateral offset of the clamp (issue 10: two tight loops and 109 N of tension were
/// returned at 0.7·L): the arch carries the elastica's compression (the offset changes it by
/// O((1 cm/L)²): within 1 % here), stable, in the plane, without loops (|x| below the
/// elastica's middle deflection plus the offset).
#[test]
fn an_offset_clamp_still_gives_the_compressed_arch() {
    let ei = strip().bending_stiffness_y();
    for d in CHORDS {
        let (p, _, w) = clamped_elastica(ei, d);
        for model in MODELS {
            let what = format!("chord {d}, offset 1 cm, {model}");
            let s = solved(model, clamp_at(0.01, d, 0.0), &what);
            let force = -s.tip_wrench.force.z;
            assert!(
                (force - p).abs() < 1e-2 * p,
                "{what}: compression {force} vs {p}"
            );
            let reach = s.shape.iter().map(|q| q.x.abs()).fold(0.0, f64::max);
            assert!(
                reach < w + 0.02,
                "{what}: the rod reaches {reach}, the arch {w}"
            );
            assert!(
                s.shape.iter().all(|q| q.y.abs() < 1e-9),
                "{what}: left the plane"
            );
        }
    }
}

/// Shortening with one radian of twist, spatial models: the twisted rod buckles out of the
/// plane (a bent, twisted shape), stable, carrying a compression of the Euler scale — between
/// 0.3 and 2 times the planar elastica's, not the EA·ΔL/L of the straight rod pushed
/// together (issue 10: the continuation followed that, 17.6 kN at 10 %). No closed form
/// covers this shape: the claim is the stable buckled branch and its force scale.
#[test]
fn twisted_and_shortened_rods_buckle_out_of_the_plane() {
    let ei = strip().bending_stiffness_y();
    for d in CHORDS {
        let (p, _, _) = clamped_elastica(ei, d);
        for offset in [0.0, 0.01] {
            for model in [ElementModel::ThinExtensible, ElementModel::Full] {
                let what = format!("chord {d}, offset {offset}, twist 1 rad, {model}");
                let s = solved(model, clamp_at(offset, d, 1.0), &what);
                let force = -s.tip_wrench.force.z;
                assert!(
                    force > 0.3 * p && force < 2.0 * p,
                    "{what}: compression {force} vs the planar elastica's {p}"
                );
                let out = s.shape.iter().map(|q| q.y.abs()).fold(0.0, f64::max);
                assert!(out > 1e-3, "{what}: stayed in the plane");
            }
        }
    }
}

/// A round rod (the fair case the strip avoids): its planar arch bulging in the plane of a
/// 1 cm clamp offset is a saddle in 3-D (the arch turned about the clamps' axis lowers the
/// energy, by O(offset²)), and the stable equilibrium is the arch turned a quarter turn, in
/// the plane across the offset (the offset taken by a small S in its own plane). Every
/// spatial model, from cold: stable; the elastica's compression within 1 %; the arch's
/// middle deflection, now along y, within 2 % of the elastica's; along the offset within
/// three offsets (the S that takes the offset; the in-plane saddle reaches the arch's height).
#[test]
fn a_round_rod_with_an_offset_clamp_turns_its_arch_across_the_offset() {
    let rod = Rod {
        section: Section::circle(1e-3),
        ..strip()
    };
    let ei = rod.bending_stiffness_y();
    for d in [0.99, 0.9, 0.7, 0.5] {
        let (p, _, w) = clamped_elastica(ei, d);
        for model in [
            ElementModel::Thin,
            ElementModel::ThinExtensible,
            ElementModel::Full,
        ] {
            let what = format!("round rod, chord {d}, offset 1 cm, {model}");
            let s = solve(
                &Problem::new(rod, model, 60, clamp_at(0.01, d, 0.0)),
                &SolveParams::default(),
                None,
            )
            .unwrap_or_else(|e| panic!("{what}: {e}"));
            assert!(
                matches!(s.report.stability, Stability::Stable { .. }),
                "{what}: {:?}",
                s.report.stability
            );
            let force = -s.tip_wrench.force.z;
            assert!(
                (force - p).abs() < 1e-2 * p,
                "{what}: compression {force} vs {p}"
            );
            let middle = s.shape[30].y.abs();
            assert!(
                (middle - w).abs() < 2e-2 * w,
                "{what}: middle deflection across the offset {middle} vs {w}"
            );
            let along = s.shape.iter().map(|q| q.x.abs()).fold(0.0, f64::max);
            assert!(along < 0.03, "{what}: reaches {along} along the offset");
        }
    }
}
