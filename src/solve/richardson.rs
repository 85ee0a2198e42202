//! Richardson extrapolation of the solutions at n and 2n elements.
//!
//! | symbol | identifier |
//! |---|---|
//! | h = δ₁ = l/n₁, h/2 = δ₂ | [`Extrapolated::segments`] = (n₁, n₂ = 2n₁) |
//! | x₁, x₂ (a result at n₁ and n₂) | `coarse`, `fine` |
//! | x* (the extrapolated result) | [`Extrapolated`] |
//! | g = (R, p) ∈ SE(3) (tip pose) | [`Extrapolated::tip`] |
//!
//! Every element is symmetric about its centre (δ/2, the joints, δ/2), so a result's error
//! has an expansion in even powers of the element length: x(h) = x* + C h² + D h⁴ + … .
//! Eliminating C between h and h/2 gives x* = x₂ + (x₂ − x₁)/3 + O(h⁴) for vector results
//! (end wrenches, effective length, centreline points). The prismatic joints of the
//! extensible models act after the element's rotation, which adds odd terms, of the order
//! of the strain: measured by `rodchain bench` on the paper's rod, the pairs of the `full`
//! model (shear joints, shear strain ~1e-5) converge as n⁻³, and those of the
//! `*-extensible` models as n⁻⁴ down to about 1e-9·L, where an O(h) term of the axial
//! strain remains. The resolution study (`resolution.rs`, which calls this module) measures
//! the order instead of assuming it.
//!
//! **The tip pose** is combined on SE(3), not by averaging matrices:
//! g* = g₂ · exp(⅓ · log(g₁⁻¹ g₂)). Why: write each result as the exact pose moved by a
//! small right perturbation, g(h) = g*·exp(ξ(h)), with ξ(h) = ξ₂h² + O(h⁴) (g*⁻¹g(h) is a
//! smooth, even function of h equal to the identity at h = 0). By the
//! Baker–Campbell–Hausdorff formula, log(exp(a) exp(b)) = a + b + ½\[a, b\] + …, and the
//! bracket of two terms that are parallel at leading order is O(h⁶). So, with h₁ = 2h₂,
//! log(g₁⁻¹g₂) = −ξ(h₁) + ξ(h₂) + O(h⁶) = −3ξ₂h₂² + O(h⁴), and
//! g₂·exp(⅓ log(g₁⁻¹g₂)) = g*·exp(ξ₂h₂² + O(h⁴))·exp(−ξ₂h₂² + O(h⁴)) = g*·exp(O(h⁴)):
//! the linear rule applied in the Lie algebra at g₂, and always a rigid motion.
//!
//! **The shape** is extrapolated at the n₁ + 1 points the two chains share (every other
//! point of the fine chain). At the fine chain's other points the correction c = (x₂ − x₁)/3
//! is the mean of its two neighbours': c(σ) = C(σ)h² + O(h⁴) is smooth along the rod, so
//! linear interpolation adds an error O(h²)·O(h²) and the whole shape stays fourth order,
//! n₂ + 1 points like the fine chain's.

use nalgebra::{Isometry3, Point3, Translation3};

use super::driver::solve;
use super::error::SolveError;
use super::params::SolveParams;
use super::problem::Problem;
use super::prolong::prolong;
use super::report::{Solution, State};
use crate::math::{se3, Wrench};

/// A Richardson-extrapolated result from the solutions at n₁ and n₂ = 2n₁ elements, all in W
/// like [`Solution`]'s fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Extrapolated {
    /// (n₁, n₂ = 2n₁), the elements of the two solutions combined.
    pub segments: (usize, usize),
    /// The tip frame in W (world_from_tip), g₂·exp(⅓ log(g₁⁻¹g₂)).
    pub tip: Isometry3<f64>,
    /// The wrench the outside applies to the rod at the tip: components in W, moment about
    /// the (extrapolated) tip point.
    pub tip_wrench: Wrench,
    /// The wrench the support applies to the rod at the base: components in W, moment about
    /// the base point.
    pub base_wrench: Wrench,
    /// The centreline at the fine chain's n₂ + 1 element boundaries in W, base first.
    pub shape: Vec<Point3<f64>>,
    /// l \[m\], the effective length (the rod length except for a guide).
    pub length: f64,
    /// For a guide: the free end beyond it, the guide frame moved by L₀ − l along its z.
    pub end: Option<Isometry3<f64>>,
}

/// x₂ + (x₂ − x₁)/3.
fn linear<T>(coarse: T, fine: T) -> T
where
    T: Copy
        + std::ops::Sub<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    fine + (fine - coarse) * (1.0 / 3.0)
}

fn wrench(coarse: &Wrench, fine: &Wrench) -> Wrench {
    Wrench::new(
        linear(coarse.moment, fine.moment),
        linear(coarse.force, fine.force),
    )
}

/// Combines the solutions of one problem at n₁ and n₂ = 2n₁ elements (see the module
/// documentation). An error names `segments` if the two do not form such a pair.
pub fn extrapolate(coarse: &Solution, fine: &Solution) -> Result<Extrapolated, SolveError> {
    let (n1, n2) = (coarse.chain.segments, fine.chain.segments);
    if n2 != 2 * n1 || coarse.shape.len() != n1 + 1 || fine.shape.len() != n2 + 1 {
        return Err(SolveError::Invalid {
            field: "segments",
            message: format!(
                "Richardson extrapolation combines solutions at n and 2n elements, got {n1} and {n2}"
            ),
        });
    }
    // g* = g₂ · exp(⅓ log(g₁⁻¹ g₂))
    let step = se3::log(&(coarse.tip.inverse() * fine.tip));
    let tip = fine.tip * se3::exp(&se3::Twist::new(step.angular / 3.0, step.linear / 3.0));
    // corrections at the shared points, then at the fine chain's points between them
    let correction: Vec<_> = coarse
        .shape
        .iter()
        .enumerate()
        .map(|(k, p1)| (fine.shape[2 * k] - p1) / 3.0)
        .collect();
    let shape = fine
        .shape
        .iter()
        .enumerate()
        .map(|(i, p2)| {
            let c = if i % 2 == 0 {
                correction[i / 2]
            } else {
                (correction[i / 2] + correction[i / 2 + 1]) * 0.5
            };
            p2 + c
        })
        .collect();
    let length = linear(coarse.state.length, fine.state.length);
    // end = guide·T(L₀ − l), so end* = end₂·T(l₂ − l*)
    let end = fine
        .end
        .map(|end| end * Translation3::new(0.0, 0.0, fine.state.length - length));
    Ok(Extrapolated {
        segments: (n1, n2),
        tip,
        tip_wrench: wrench(&coarse.tip_wrench, &fine.tip_wrench),
        base_wrench: wrench(&coarse.base_wrench, &fine.base_wrench),
        shape,
        length,
        end,
    })
}

/// Solves `problem` at its n (from `warm` when given, otherwise from the straight rod) and
/// at 2n (from the first solution carried over by [`prolong`]), and extrapolates:
/// (coarse, fine, extrapolated). The fine solve costs a few Newton iterations.
pub fn solve_richardson(
    problem: &Problem,
    params: &SolveParams,
    warm: Option<&State>,
) -> Result<(Solution, Solution, Extrapolated), SolveError> {
    let coarse = solve(problem, params, warm)?;
    let fine_problem = Problem {
        segments: 2 * problem.segments,
        ..*problem
    };
    let start = prolong(&coarse.state, problem.model, fine_problem.segments);
    let fine = solve(&fine_problem, params, start.as_ref())?;
    let extrapolated = extrapolate(&coarse, &fine)?;
    Ok((coarse, fine, extrapolated))
}

impl Extrapolated {
    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        let v = |x: &nalgebra::Vector3<f64>| x.iter().all(|c| c.is_finite());
        let pose = |p: &Isometry3<f64>| {
            v(&p.translation.vector) && p.rotation.coords.iter().all(|c| c.is_finite())
        };
        pose(&self.tip)
            && self.end.as_ref().is_none_or(pose)
            && [&self.tip_wrench, &self.base_wrench]
                .iter()
                .all(|w| v(&w.force) && v(&w.moment))
            && self.shape.iter().all(|p| v(&p.coords))
            && self.length.is_finite()
    }
}
