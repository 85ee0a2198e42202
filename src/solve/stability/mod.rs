//! Stability of an equilibrium under conservative loads, in O(N) at every n
//! (`docs/solver.md` §3): the energy Hessian in body coordinates is block tridiagonal, its
//! inertia at an equilibrium is the joint-coordinate Hessian's (Sylvester: H_ψ = Tᵀ H_θ T
//! there), a block LDLᵀ counts its negative eigenvalues, and a held tip reduces it to the
//! constraints' tangent space by Haynsworth's formula (`reduced`).
//!
//! A planar chain is judged in 3-D: at a planar state under in-plane loads the spatial
//! Hessian splits into the in-plane part (the planar chain's) and the out-of-plane part
//! (bending about x and torsion), which a planar model cannot see; both are counted.

mod branch;
mod constrained;
mod reduced;

pub(crate) use branch::{seek_stable_branch, turned, AMPLITUDES, FLIP_AMPLITUDES};
pub(crate) use constrained::{constrained_verdict, Constrained};

use nalgebra::{DVector, Vector3};

use super::block_tridiagonal::BlockTridiagonal;
use super::energy::{tip_jacobian, with_block_size};
use super::params::SolveParams;
use super::report::{Stability, State};
use super::system::{Kind, System};
use crate::rod::ElementModel;
use reduced::{Count, Reduced};

/// A stability verdict and, when unstable, the most unstable direction.
#[derive(Clone, Debug)]
pub(crate) struct Assessment {
    pub(crate) stability: Stability,
    /// The eigenvector of the lowest reduced eigenvalue, in the solved model's body
    /// coordinates (unit length); `None` when stable. When a planar chain is unstable only
    /// out of its plane (which it cannot follow), its lowest in-plane eigenvector instead:
    /// a large move along it may reach another in-plane equilibrium that is stable in 3-D
    /// (the arch bulging the other way), see `out_of_plane`.
    pub(crate) direction: Option<DVector<f64>>,
    /// Whether `direction` is such an in-plane fall-back.
    pub(crate) out_of_plane: bool,
}

impl Assessment {
    fn not_assessed(reason: &'static str) -> Self {
        Self {
            stability: Stability::NotAssessed(reason),
            direction: None,
            out_of_plane: false,
        }
    }
}

/// The verdict of one Hessian.
struct Verdict {
    negative: usize,
    min_eigenvalue: f64,
    direction: Option<DVector<f64>>,
    /// Whether λ_min is zero within the Hessian's rounding (see [`neutral_threshold`]).
    neutral: bool,
}

/// The factor c of the rounding threshold c·D·ε·h below which |λ_min| is zero
/// (`docs/solver.md` §3.4).
const NEUTRAL_ROUNDING: f64 = 16.0;

/// How much of a neutral direction's curvature a residual can fake: at a state whose
/// gradient g is not zero, a direction X of exact symmetry (E(exp(tX)x) = E(x)) has
/// XᵀHX = −gᵀ(DX·X), which is at most ‖g‖₂ for a unit rigid turn; with ‖g‖₂ ≤ √N·‖g‖_∞
/// and ‖g‖_∞ ≤ r·h (r the scaled residual) this bounds |λ_min| by √N·r·h, with a
/// margin of 10 (`docs/solver.md` §3.4).
const RESIDUAL_MARGIN: f64 = 10.0;

/// The rounding threshold of the Hessian's lowest eigenvalue: Weyl's bound
/// |λ(H + δH) − λ(H)| ≤ ‖δH‖₂ ≤ ‖δH‖_∞, where each row of the block-tridiagonal H has 3D
/// entries and each entry, a short sum of products, carries a few ε of the largest
/// diagonal entry h: ‖δH‖_∞ ≲ 3D·5ε·h ≈ 16·D·ε·h.
fn neutral_threshold(block: usize, scale: f64) -> f64 {
    NEUTRAL_ROUNDING * block as f64 * f64::EPSILON * scale
}

/// Assesses the equilibrium x of `system`.
pub(crate) fn assess(system: &System, x: &State, params: &SolveParams) -> Assessment {
    if !params.assess_stability {
        return Assessment::not_assessed("stability assessment is switched off");
    }
    match system.kind {
        Kind::Load if !system.loads.is_conservative(system.model.is_planar()) => {
            return Assessment::not_assessed(
                "the load is not conservative (a follower load, or a couple on a spatial rod)",
            )
        }
        Kind::Guide { .. } => {
            return Assessment::not_assessed(
                "not assessed for a sliding guide: its free-length condition (no force along the guide) is not the stationarity of an energy",
            )
        }
        _ => {}
    }
    let Some((spatial, x3)) = system.spatial_equivalent(x) else {
        return match verdict(system, x, params) {
            Ok(v) => Assessment::from_verdict(v, None),
            Err(reason) => Assessment::not_assessed(reason),
        };
    };
    // a planar chain: its spatial twin counts both parts; the in-plane verdict gives the
    // direction a planar chain can follow
    if system.loads.tip_couple != Vector3::zeros() {
        return match verdict(system, x, params) {
            Ok(v) if v.negative > 0 && !v.neutral => Assessment::from_verdict(v, None),
            Ok(_) => Assessment::not_assessed(
                "stable in its plane; out of the plane a dead tip couple is not conservative, so the out-of-plane stability is not assessed",
            ),
            Err(reason) => Assessment::not_assessed(reason),
        };
    }
    let whole = match verdict(&spatial, &x3, params) {
        Ok(v) => v,
        Err(reason) => return Assessment::not_assessed(reason),
    };
    if whole.negative == 0 || whole.neutral {
        return Assessment::from_verdict(whole, None);
    }
    match verdict(system, x, params) {
        Ok(own) if own.negative > 0 && !own.neutral => {
            Assessment::from_verdict(own, Some(whole.negative))
        }
        // unstable out of its plane only
        _ => Assessment {
            stability: Stability::Unstable {
                min_eigenvalue: whole.min_eigenvalue,
                negative: whole.negative,
            },
            direction: lowest_direction(system, x),
            out_of_plane: true,
        },
    }
}

impl Assessment {
    fn from_verdict(v: Verdict, negative: Option<usize>) -> Self {
        if v.neutral {
            Self {
                stability: Stability::Neutral {
                    min_eigenvalue: v.min_eigenvalue,
                },
                direction: None,
                out_of_plane: false,
            }
        } else if v.negative == 0 {
            Self {
                stability: Stability::Stable {
                    min_eigenvalue: v.min_eigenvalue,
                },
                direction: None,
                out_of_plane: false,
            }
        } else {
            Self {
                stability: Stability::Unstable {
                    min_eigenvalue: v.min_eigenvalue,
                    negative: negative.unwrap_or(v.negative),
                },
                direction: v.direction,
                out_of_plane: false,
            }
        }
    }
}

/// The lowest eigenvector of the (reduced) energy Hessian at any state x, in the model's
/// body coordinates: at an equilibrium its most unstable direction, elsewhere a direction
/// of least resistance (to restart from when an iteration cannot converge there).
pub(crate) fn lowest_direction(system: &System, x: &State) -> Option<DVector<f64>> {
    with_block_size!(system.model, D => lowest_of::<D>(system, x))
}

fn lowest_of<const D: usize>(system: &System, x: &State) -> Option<DVector<f64>> {
    let (mut reduced, _) = reduced_at::<D>(system, x);
    let unstable = !matches!(reduced.count(0.0), Count::Below(0));
    reduced.lowest(unstable).map(|l| l.vector).or_else(|| {
        // the held directions are dependent there (an inextensible chain straight along
        // its held axis): the unconstrained Hessian's lowest mode instead
        let (reduced, _) = reduced_at::<D>(system, x);
        let metric = crate::solve::descent::elastic_metric::<D>(&system.chain(x.length));
        let mut free = reduced.without_constraints().with_metric(metric);
        let unstable = !matches!(free.count(0.0), Count::Below(0));
        free.lowest(unstable).map(|l| l.vector)
    })
}

/// The rows of the 6-row tip Jacobian that a held tip constrains.
fn constraint_rows(model: ElementModel, kind: &Kind) -> &'static [usize] {
    match (kind, model.is_planar()) {
        (Kind::Pose(_), false) => &[0, 1, 2, 3, 4, 5],
        (Kind::Pose(_), true) => &[1, 3, 5],
        (Kind::Pin(_), false) => &[3, 4, 5],
        (Kind::Pin(_), true) => &[3, 5],
        _ => &[],
    }
}

/// The verdict at the equilibrium x: neutral if its lowest eigenvalue is within
/// [`neutral_threshold`] of zero there. One above that but small enough that the residual
/// could account for it ([`RESIDUAL_MARGIN`]) is judged again at x polished to its
/// rounding floor (the iteration at tolerance 0, a few iterations; its cost is not in the
/// report's count), where only rounding is left: neutral if it is within
/// [`neutral_threshold`] of zero.
fn verdict(system: &System, x: &State, params: &SolveParams) -> Result<Verdict, &'static str> {
    let first = with_block_size!(system.model, D => verdict_of::<D>(system, x))?;
    let (v, scale) = first;
    let block = system.model.dofs();
    let rounding = neutral_threshold(block, scale);
    let residual = system.eval(x, 1.0).norm;
    let n = x.q.len() as f64;
    let contaminated = rounding + RESIDUAL_MARGIN * n.sqrt() * residual * scale;
    if v.min_eigenvalue.abs() > contaminated {
        return Ok(v);
    }
    // already within rounding where it was found: no polishing needed to say so
    if v.min_eigenvalue.abs() <= rounding {
        let mut v = v;
        v.neutral = true;
        return Ok(v);
    }
    let polish = SolveParams {
        tolerance: 0.0,
        ..*params
    };
    let polished = crate::solve::descent::equilibrium(
        system,
        1.0,
        x.clone(),
        &polish,
        &mut crate::solve::newton::Budget::new(POLISH_ITERATIONS),
    )
    .ok()
    .filter(|c| system.configuration_distance(&c.state, x) < 1e-6);
    let (mut v, scale) = match polished {
        Some(c) => with_block_size!(system.model, D => verdict_of::<D>(system, &c.state))
            .unwrap_or((v, scale)),
        None => (v, scale),
    };
    // negative eigenvalues all within rounding (λ_min is the lowest), or none
    v.neutral = v.min_eigenvalue.abs() <= neutral_threshold(block, scale);
    Ok(v)
}

/// The iterations polishing an equilibrium may take (from a scaled residual of 1e-10,
/// Newton's quadratic convergence reaches rounding in two or three).
const POLISH_ITERATIONS: usize = 8;

/// The Hessian at x reduced by the held tip's constraint rows, and its scale (the largest
/// entry of a diagonal block).
fn reduced_at<const D: usize>(system: &System, x: &State) -> (Reduced<D>, f64) {
    let ev = system.eval(x, 1.0);
    let mut hessian = BlockTridiagonal::<D>::zeros(system.segments);
    ev.assemble_hessian::<D>(&x.q, &mut hessian);
    let scale = hessian
        .diagonal
        .iter()
        .map(|b| b.amax())
        .fold(f64::MIN_POSITIVE, f64::max);
    let rows = constraint_rows(system.model, &system.kind);
    let mut jac = Vec::new();
    if !rows.is_empty() {
        tip_jacobian::<D>(&ev.chain, &ev.kin, &x.q, &mut jac);
    }
    let n = x.q.len();
    let a = rows
        .iter()
        .map(|&r| {
            let mut row = DVector::zeros(n);
            for (e, block) in jac.iter().enumerate() {
                for c in 0..D {
                    row[e * D + c] = block[(r, c)];
                }
            }
            row
        })
        .collect();
    (Reduced::new(hessian, a), scale)
}

/// The verdict at x and the Hessian's scale h (the largest entry of a diagonal block).
fn verdict_of<const D: usize>(system: &System, x: &State) -> Result<(Verdict, f64), &'static str> {
    let (mut reduced, scale) = reduced_at::<D>(system, x);
    // an exactly singular pivot at σ = 0 (a critical equilibrium): count below −ε·scale
    let mut negative = None;
    for shift in [0.0, -1e-12 * scale, -1e-9 * scale] {
        match reduced.count(shift) {
            Count::Below(k) => {
                negative = Some(k);
                break;
            }
            Count::Singular => continue,
            Count::Degenerate => {
                return Err("the held tip's Schur complement is singular here: the constraints are dependent (a rod straight along its held axis) or the energy has a neutral direction (a round rod's arch between coaxial clamps, free to turn about their axis), so the verdict would be marginal")
            }
        }
    }
    let negative =
        negative.ok_or("the energy Hessian is singular here (a critical equilibrium)")?;
    let lowest = reduced.lowest(negative > 0);
    let min_eigenvalue = lowest.as_ref().map_or(0.0, |l| l.value);
    // the direction to leave along: the lowest of the pencil (H, M_el), the smoothest
    let direction = if negative > 0 {
        let metric = crate::solve::descent::elastic_metric::<D>(&system.chain(x.length));
        reduced
            .with_metric(metric)
            .lowest(true)
            .map(|l| l.vector)
            .or(lowest.map(|l| l.vector))
    } else {
        None
    };
    Ok((
        Verdict {
            negative,
            min_eigenvalue,
            direction,
            neutral: false,
        },
        scale,
    ))
}
