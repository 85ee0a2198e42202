//! The reference problems of `rodchain bench`, each with its exact answer from the
//! `rodchain-reference` crate, which shares no code with the solver.
//!
//! All use the paper's glass-fibre rod (r = 1 mm, E = 56 GPa, G = 21.5 GPa, κ = 0.9). An
//! inextensible model (`planar`, `thin`) is measured against the Kirchhoff rod, an
//! extensible one against Reissner's rod with the same strains (`*-extensible`: EA; `full`:
//! EA and κGA), solved by shooting where there is no closed form; a centreline is integrated
//! from the exact base wrench.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{LoadFrame, Problem, TipCondition};
use rodchain_reference::{elastica, guided, helix, kirchhoff};

use super::measure::{Exact, Headline};

/// The centreline grid of the exact answers: σ = k/1600 of the length, a multiple of every
/// n swept (and of 64, for the tolerance's multiples of 16 to share 17 points or more).
pub(crate) const SHAPE_GRID: usize = 1600;
/// RK4 steps per grid interval of a reference centreline (Richardson with half as many).
const STEPS: usize = 8;

/// One problem of the sweep and the element models it is measured with.
pub(crate) struct BenchProblem {
    /// A short name (file names, JSON).
    pub(crate) name: String,
    /// What it is, for the report.
    pub(crate) title: String,
    /// Where its exact answer comes from, for the report.
    pub(crate) reference: String,
    /// The models, the first the default (for the tolerance runs), each with its problem
    /// and answer.
    pub(crate) runs: Vec<Run>,
    /// What the headline error and the tolerance's estimate measure.
    pub(crate) headline: Headline,
}

/// One model of a problem.
pub(crate) struct Run {
    /// The problem with this model (`segments` is set per solve).
    pub(crate) problem: Problem,
    /// Its exact answer.
    pub(crate) exact: Exact,
}

impl Run {
    fn new(problem: &Problem, model: ElementModel, exact: Exact) -> Self {
        Self {
            problem: Problem { model, ..*problem },
            exact,
        }
    }
}

/// The paper's glass-fibre rod, `length` long.
pub(crate) fn paper_rod(length: f64, density: f64) -> Rod {
    Rod {
        length,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density,
        },
    }
}

fn dead(force: Vector3<f64>, moment: Vector3<f64>) -> TipCondition {
    TipCondition::Load {
        wrench: Wrench::new(moment, force),
        frame: LoadFrame::World,
    }
}

/// The reference rod of `model`: Kirchhoff for the inextensible models, Reissner with the
/// model's strains otherwise.
fn reference_rod(rod: &Rod, model: ElementModel) -> Result<kirchhoff::Rod, String> {
    let base = kirchhoff::Rod::new(
        rod.length,
        rod.bending_stiffness_x(),
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
    );
    let (ea, ga) = (rod.axial_stiffness(), rod.shear_stiffness());
    let strains = match model {
        ElementModel::Planar | ElementModel::Thin => None,
        ElementModel::PlanarExtensible | ElementModel::ThinExtensible => Some((ea, f64::INFINITY)),
        ElementModel::Full => Some((ea, ga)),
    };
    match strains {
        None => base,
        Some((ea, ga)) => base.and_then(|r| r.with_strains(ea, ga, ga)),
    }
    .map_err(|e| format!("reference rod: {e}"))
}

fn grid(
    length: f64,
    f: impl Fn(f64) -> Result<Vector3<f64>, String>,
) -> Result<Vec<Vector3<f64>>, String> {
    (0..=SHAPE_GRID)
        .map(|k| f(length * k as f64 / SHAPE_GRID as f64))
        .collect()
}

/// A tip load (and weight) problem solved by shooting on the reference rod of `model`; the
/// exact answer and the tip rotation.
fn shooting(problem: &Problem, model: ElementModel) -> Result<(Exact, Rotation3<f64>), String> {
    let rod = reference_rod(&problem.rod, model)?;
    let (f, m) = match problem.tip {
        TipCondition::Load { wrench, .. } => (wrench.force, wrench.moment),
        _ => return Err("shooting reference: a tip load problem".into()),
    };
    let q = problem.gravity * problem.rod.mass_per_length();
    let s = kirchhoff::solve_load(&rod, &f, &m, &q).map_err(|e| format!("shooting: {e}"))?;
    let shape = kirchhoff::centreline(&rod, &q, &-s.base_force, &-s.base_moment, SHAPE_GRID, STEPS);
    let exact = Exact {
        tip: s.tip_position,
        tip_wrench: Wrench::new(m, f),
        base_wrench: Wrench::new(s.base_moment, s.base_force),
        shape,
    };
    Ok((exact, s.tip_rotation))
}

/// A planar cantilever under a dead force α·EI/L² perpendicular to it.
fn cantilever(alpha: f64) -> Result<BenchProblem, String> {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let force = Vector3::new(alpha * ei, 0.0, 0.0);
    let problem = Problem::new(rod, ElementModel::Planar, 1, dead(force, Vector3::zeros()));
    let tip = elastica::cantilever_tip_force(1.0, ei, force.x, 0.0)
        .map_err(|e| format!("elastica: {e}"))?
        .position;
    let m0 = tip.cross(&force); // the internal moment at the clamp, p(L) × F
    let inextensible = Exact {
        tip,
        tip_wrench: Wrench::new(Vector3::zeros(), force),
        base_wrench: Wrench::new(-m0, -force),
        shape: kirchhoff::centreline(
            &reference_rod(&rod, ElementModel::Planar)?,
            &Vector3::zeros(),
            &force,
            &m0,
            SHAPE_GRID,
            STEPS,
        ),
    };
    let mut runs = vec![
        Run::new(&problem, ElementModel::Planar, inextensible.clone()),
        Run::new(&problem, ElementModel::Thin, inextensible),
    ];
    for model in [
        ElementModel::PlanarExtensible,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ] {
        runs.push(Run::new(&problem, model, shooting(&problem, model)?.0));
    }
    Ok(BenchProblem {
        name: format!("cantilever-a{alpha}"),
        title: format!("planar cantilever, dead tip force α = PL²/EI = {alpha}"),
        reference: "elliptic-integral elastica (inextensible models), Reissner-rod shooting (extensible: EA; full: EA and κGA); centreline integrated from the base wrench".into(),
        runs,
        headline: Headline::Tip,
    })
}

/// A pure tip moment that rolls the rod into a half circle (exact for every model: no force).
fn half_circle() -> Result<BenchProblem, String> {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let moment = Vector3::new(0.0, PI * ei, 0.0);
    let at = |s: f64| {
        elastica::pure_moment_circle(s, ei, moment.y)
            .map(|t| t.position)
            .map_err(|e| format!("circle: {e}"))
    };
    let exact = Exact {
        tip: at(1.0)?,
        tip_wrench: Wrench::new(moment, Vector3::zeros()),
        base_wrench: Wrench::new(-moment, Vector3::zeros()),
        shape: grid(1.0, |s| {
            if s == 0.0 {
                Ok(Vector3::zeros())
            } else {
                at(s)
            }
        })?,
    };
    let problem = Problem::new(rod, ElementModel::Planar, 1, dead(Vector3::zeros(), moment));
    Ok(BenchProblem {
        name: "half-circle".into(),
        title: "pure tip moment πEI/L: a half circle".into(),
        reference: "circular arc (closed form)".into(),
        runs: ALL_MODELS
            .iter()
            .map(|&m| Run::new(&problem, m, exact.clone()))
            .collect(),
        headline: Headline::Tip,
    })
}

/// Every element model, the planar ones first.
pub(crate) const ALL_MODELS: [ElementModel; 5] = [
    ElementModel::Planar,
    ElementModel::PlanarExtensible,
    ElementModel::Thin,
    ElementModel::ThinExtensible,
    ElementModel::Full,
];

/// The fixed–guided limb of the paper's mechanism (CZ18 §5): l unknown, guide at
/// (0.03, 0, 0.075) m along +z, L₀ = 0.115 m.
fn guide() -> Result<BenchProblem, String> {
    let rod = paper_rod(0.1, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let (x, z, total) = (0.03, 0.075, 0.115);
    let g = guided::fixed_guided_through(ei, x, z).map_err(|e| format!("fixed-guided: {e}"))?;
    let (l, p, m) = (g.effective_length, g.lateral_force, g.moment);
    let limb = kirchhoff::Rod::isotropic(l, ei, gj).map_err(|e| format!("{e}"))?;
    let m0 = Vector3::new(0.0, m + g.z_end * p, 0.0); // M + p(l) × (P, 0, 0)
    let exact = Exact {
        tip: Vector3::new(x, 0.0, z + total - l), // the free end beyond the guide
        tip_wrench: Wrench::new(Vector3::new(0.0, m, 0.0), Vector3::new(p, 0.0, 0.0)),
        base_wrench: Wrench::new(Vector3::new(0.0, m, 0.0), Vector3::new(-p, 0.0, 0.0)),
        shape: kirchhoff::centreline(
            &limb,
            &Vector3::zeros(),
            &Vector3::new(p, 0.0, 0.0),
            &m0,
            SHAPE_GRID,
            STEPS,
        ),
    };
    let tip = TipCondition::Guide {
        world_from_guide: Isometry3::from_parts(
            Translation3::new(x, 0.0, z),
            UnitQuaternion::identity(),
        ),
        total_length: total,
    };
    let problem = Problem::new(rod, ElementModel::Planar, 1, tip);
    Ok(BenchProblem {
        name: "guide".into(),
        title: "fixed–guided limb of the paper's mechanism (l unknown)".into(),
        reference: "fixed–guided closed form by antisymmetry (two elastica halves); centreline integrated from the base wrench; errors over the case's length 0.1 m".into(),
        runs: vec![
            Run::new(&problem, ElementModel::Planar, exact.clone()),
            Run::new(&problem, ElementModel::Thin, exact),
        ],
        headline: Headline::End,
    })
}

/// A spatial tip couple on the isotropic rod: a 1.5-turn helix (exact for every spatial
/// model: no force).
fn helix() -> Result<BenchProblem, String> {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let moment = helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let at = |s: f64| {
        helix::pure_couple(s, ei, gj, moment)
            .map(|t| t.position)
            .map_err(|e| format!("helix: {e}"))
    };
    let exact = Exact {
        tip: at(1.0)?,
        tip_wrench: Wrench::new(moment, Vector3::zeros()),
        base_wrench: Wrench::new(-moment, Vector3::zeros()),
        shape: grid(1.0, |s| {
            if s == 0.0 {
                Ok(Vector3::zeros())
            } else {
                at(s)
            }
        })?,
    };
    let models = [
        ElementModel::Thin,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ];
    let problem = Problem::new(rod, ElementModel::Thin, 1, dead(Vector3::zeros(), moment));
    Ok(BenchProblem {
        name: "helix".into(),
        title: "spatial tip couple: a 1.5-turn helix".into(),
        reference: "Kirchhoff helix (closed form)".into(),
        runs: models
            .iter()
            .map(|&m| Run::new(&problem, m, exact.clone()))
            .collect(),
        headline: Headline::Tip,
    })
}

/// A spatial tip wrench, given back as the tip pose it produces: the tip wrench is the answer.
fn spatial_pose() -> Result<BenchProblem, String> {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let force = Vector3::new(0.6, -0.4, -0.3) * ei;
    let moment = Vector3::new(0.3, 0.2, -0.4) * ei;
    let load = Problem::new(rod, ElementModel::Full, 1, dead(force, moment));
    let mut runs = Vec::new();
    for model in [ElementModel::ThinExtensible, ElementModel::Full] {
        // each model is clamped where its own reference rod's tip goes under the wrench
        let (exact, rotation) = shooting(&load, model)?;
        let pose = Isometry3::from_parts(
            Translation3::from(exact.tip),
            UnitQuaternion::from_rotation_matrix(&rotation),
        );
        let problem = Problem {
            tip: TipCondition::Pose(pose),
            ..load
        };
        runs.push(Run::new(&problem, model, exact));
    }
    Ok(BenchProblem {
        name: "spatial-pose".into(),
        title: "spatial tip wrench given back as a clamped tip pose".into(),
        reference: "Reissner-rod shooting under the wrench (EA; full: EA and κGA); each model's tip is clamped where that rod's tip goes".into(),
        runs,
        headline: Headline::Centreline,
    })
}

/// A cantilever under its own weight: 2 m, qL³/EI = 10.6, gravity across the rod.
fn heavy() -> Result<BenchProblem, String> {
    let rod = paper_rod(2.0, 1900.0);
    let problem = Problem {
        gravity: Vector3::new(-9.81, 0.0, 0.0),
        ..Problem::new(
            rod,
            ElementModel::Planar,
            1,
            dead(Vector3::zeros(), Vector3::zeros()),
        )
    };
    let runs = ALL_MODELS
        .iter()
        .map(|&m| shooting(&problem, m).map(|(e, _)| Run::new(&problem, m, e)))
        .collect::<Result<_, _>>()?;
    Ok(BenchProblem {
        name: "gravity".into(),
        title: "heavy cantilever under its own weight, qL³/EI = 10.6".into(),
        reference: "Kirchhoff / Reissner-rod shooting with the distributed weight".into(),
        runs,
        headline: Headline::Tip,
    })
}

/// The reference problems of the report.
pub(crate) fn reference_problems() -> Result<Vec<BenchProblem>, String> {
    Ok(vec![
        cantilever(1.0)?,
        cantilever(10.0)?,
        cantilever(50.0)?,
        half_circle()?,
        guide()?,
        helix()?,
        spatial_pose()?,
        heavy()?,
    ])
}
