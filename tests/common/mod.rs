//! Shared builders for the solver's integration tests.
#![allow(dead_code)]

use nalgebra::{Isometry3, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, Solution, SolveParams, TipCondition};

/// Every element model.
pub const MODELS: [ElementModel; 5] = [
    ElementModel::Planar,
    ElementModel::PlanarExtensible,
    ElementModel::Thin,
    ElementModel::ThinExtensible,
    ElementModel::Full,
];

/// A 1 m rod with unequal principal stiffnesses (I_xx ≠ I_yy, J unrelated) and weight, so
/// that no coupling of the derivatives cancels by symmetry.
pub fn anisotropic_rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::general(3.0e-6, 1.1e-12, 0.8e-12, 1.5e-12),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 1900.0,
        },
    }
}

/// The glass-fibre rod of the paper's Table 1 (r = 1 mm, E = 56 GPa, G = 21.5 GPa), 1 m long.
pub fn paper_rod(length: f64, density: f64) -> Rod {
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

/// A dead tip load (world components).
pub fn dead(force: Vector3<f64>, moment: Vector3<f64>) -> TipCondition {
    TipCondition::Load {
        wrench: Wrench::new(moment, force),
        frame: LoadFrame::World,
    }
}

/// Solves with default parameters, panicking with the error's message.
pub fn solved(rod: Rod, model: ElementModel, n: usize, tip: TipCondition) -> Solution {
    let problem = Problem::new(rod, model, n, tip);
    solve(&problem, &SolveParams::default(), None).unwrap_or_else(|e| panic!("{model} n={n}: {e}"))
}

/// The least-squares slope of log(error) against log(n).
pub fn loglog_slope(points: &[(usize, f64)]) -> f64 {
    let xs: Vec<f64> = points.iter().map(|(n, _)| (*n as f64).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|(_, e)| e.ln()).collect();
    let k = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// The tip angle about +y of a planar tip frame, θ with tangent (sin θ, 0, cos θ).
pub fn planar_angle(tip: &Isometry3<f64>) -> f64 {
    let t = tip.rotation * Vector3::z();
    t.x.atan2(t.z)
}
