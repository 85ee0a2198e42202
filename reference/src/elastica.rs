//! Exact planar elastica of an inextensible Euler–Bernoulli cantilever.
//!
//! Rod clamped at the origin along `+z`, length `L`, bending stiffness `EI`,
//! deflecting in the x–z plane.  With the tangent angle `θ(s)` (rotation about
//! `+y`, tangent `(sin θ, 0, cos θ)`) the moment balance `m' = −p' × n` with a
//! constant internal force `n = F` and `m = EI θ' e_y` reads
//!
//! ```text
//! EI θ'' = −F_x cos θ + F_z sin θ = −P sin(β − θ),   θ(0) = 0,  θ'(L) = 0,
//! ```
//!
//! where `F = P (sin β, 0, cos β)`, `P = |F|`, `β ∈ (0, π)` is the angle of the
//! force from the undeformed axis.  The first integral is
//! `EI θ'²/2 = P (cos χ − cos χ_L)` with `χ = π − β + θ` (angle between the
//! tangent and `−F`).  Substituting `sin(χ/2) = k sin φ` (Frisch-Fay,
//! *Flexible Bars*, 1962, ch. 2; Zhang & Chen, "Large deflection of
//! cantilever beams under an inclined end load", 2013) gives, for the
//! inflection-free branch,
//!
//! ```text
//! k = sin(χ_L/2) = cos(ψ_L/2),     ψ_L = β − θ_L  (tip angle between tangent and F)
//! sin φ₀ = cos(β/2)/k,             √α = L √(P/EI) = K(k) − F(φ₀,k)
//! a = ∫ t·F̂ ds = L − 2 √(EI/P) (E(k) − E(φ₀,k))
//! b = ∫ t·Ĝ ds = −2 k √(EI/P) cos φ₀,          Ĝ = (cos β, 0, −sin β)
//! tip = a F̂ + b Ĝ,                              tip angle θ_L = β − ψ_L.
//! ```
//!
//! Numerics: the complementary integrals are evaluated as a single Legendre
//! integral with the addition theorem (DLMF 19.11.1/19.11.2 with `u+v = K`):
//! `K − F(φ₀) = F(γ₀)`, `E − E(φ₀) = E(γ₀) − k² sin γ₀ sin φ₀`, where
//! `sin γ₀ = cos φ₀/Δ₀`, `cos γ₀ = cos(β/2) k'/(k sin(β/2))`, `Δ(γ₀) = k'/sin(β/2)`,
//! `Δ₀ = sin(β/2)`, `k' = sin(ψ_L/2)`, `k cos φ₀ = √(sin((β+ψ_L)/2) sin(θ_L/2))`.
//! All of these are free of cancellation both for tiny loads (`θ_L → 0`) and
//! for large loads (`ψ_L → 0`, `k → 1`).  For small `γ₀` (`sin²γ₀ < 1e-3`, i.e.
//! small loads) the along-force component is rewritten with
//! `F − E = (k²/3) sin³γ R_D` as
//! `a = √(EI/P) sin γ₀ [(2k cos(β/2) − 1) − (R_F − 1) + (2k²/3) sin²γ₀ R_D]`,
//! `2k cos(β/2) − 1 = cos(β − θ_L/2) − 2 sin²(θ_L/4)`, with `R_F − 1` from
//! [`carlson_rf_minus_one`]; this keeps `x` accurate to ~1e-15 relative for
//! perpendicular loads as `α → 0` (for inclined loads `x = a sin β + b cos β`
//! still cancels, with relative error `~ε/α`).  The unknown is parametrised by
//! `σ = ln(ψ_L/θ_L)`, so that both `θ_L = β/(1+e^σ)` and `ψ_L = β/(1+e^{−σ})`
//! keep full relative precision, and `√α = F(γ₀)` is solved by Brent's method
//! on `σ ∈ [−300, 300]` (supports `√α` up to about 300).

use crate::elliptic::{carlson_rd, carlson_rf_minus_one, legendre_fe_from_parts};
use crate::{brent, RefResult, ReferenceError};
use nalgebra::Vector3;

/// Tip of a planar (x–z) cantilever.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticaTip {
    /// Tip position `[x, 0, z]` (m).
    pub position: Vector3<f64>,
    /// Tip rotation about `+y` (rad); the tip tangent is `(sin θ, 0, cos θ)`.
    pub angle: f64,
}

/// Force direction: `β` and its trigonometric functions, taken from the force
/// components so that e.g. a perpendicular load has `cos β = 0` exactly.
struct Direction {
    beta: f64,
    sin: f64,
    cos: f64,
    sin_half: f64,
    cos_half: f64,
}

impl Direction {
    fn new(fx_abs: f64, fz: f64) -> Self {
        let p = fx_abs.hypot(fz);
        let (sin, cos) = (fx_abs / p, fz / p);
        // Half angles without cancellation: use the larger one from 1 ± cos β.
        let (sin_half, cos_half) = if cos >= 0.0 {
            let ch = (0.5 * (1.0 + cos)).sqrt();
            (0.5 * sin / ch, ch)
        } else {
            let sh = (0.5 * (1.0 - cos)).sqrt();
            (sh, 0.5 * sin / sh)
        };
        Self {
            beta: fx_abs.atan2(fz),
            sin,
            cos,
            sin_half,
            cos_half,
        }
    }
}

/// Quantities of the inflection-free elastica for a given tip angle.
struct Branch {
    /// `K − F(φ₀)` (equals `√α` at the solution).
    f_comp: f64,
    /// `a √(P/EI) = (K − F₀) − 2 (E − E₀)`.
    a_scaled: f64,
    /// `k cos φ₀`.
    k_cos_phi0: f64,
}

fn branch(dir: &Direction, theta_l: f64, psi_l: f64) -> Branch {
    let (sb, cb) = (dir.sin_half, dir.cos_half);
    let (kp, k) = (0.5 * psi_l).sin_cos();
    let (sh, ch) = (0.5 * theta_l).sin_cos();
    // sin((β + ψ_L)/2) = sin(β − θ_L/2)
    let k_cos_phi0 = ((dir.sin * ch - dir.cos * sh) * sh).max(0.0).sqrt();
    let sin_phi0 = cb / k;
    let sin_g = k_cos_phi0 / (k * sb);
    let cos_g = cb * kp / (k * sb);
    let delta_g = kp / sb;
    let (f, e) = legendre_fe_from_parts(sin_g, cos_g, delta_g * delta_g, k * k);
    let s2 = sin_g * sin_g;
    let a_scaled = if s2 < 1e-3 {
        // 2k cos(β/2) − 1 = cos(β − θ_L/2) − 2 sin²(θ_L/4)
        let lead = dir.cos * ch + dir.sin * sh - 2.0 * (0.25 * theta_l).sin().powi(2);
        let rd = carlson_rd(cos_g * cos_g, delta_g * delta_g, 1.0);
        sin_g * (lead - carlson_rf_minus_one(s2, k * k * s2) + 2.0 * k * k / 3.0 * s2 * rd)
    } else {
        f - 2.0 * (e - k * k * sin_g * sin_phi0)
    };
    Branch {
        f_comp: f,
        a_scaled,
        k_cos_phi0,
    }
}

/// Exact tip of a planar cantilever under a dead tip force `(force_x, 0, force_z)`.
///
/// See the module documentation for the equations.  Load parameter
/// `α = |F| L²/EI`.  Validated (by the self-check against the Kirchhoff
/// shooting solver) for perpendicular loads `α ∈ [0.01, 100]` and inclined
/// loads up to `β = 135°` with `α ∈ [0.5, 50]`; the implementation accepts any
/// `β ∈ (0, π)` and `√α ≲ 300`.
///
/// Special cases: `force_x < 0` is mirrored (`x → −x`, `θ → −θ`); `F = 0` or
/// `force_x = 0, force_z > 0` gives the straight rod; `force_x = 0, force_z < 0`
/// (axial compression) gives the straight rod below the Euler load
/// `α < π²/4` and an error above it (non-unique equilibrium).
pub fn cantilever_tip_force(
    length: f64,
    ei: f64,
    force_x: f64,
    force_z: f64,
) -> RefResult<ElasticaTip> {
    if !(length > 0.0 && ei > 0.0 && length.is_finite() && ei.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "length and EI must be positive",
        ));
    }
    if !(force_x.is_finite() && force_z.is_finite()) {
        return Err(ReferenceError::InvalidInput("force must be finite"));
    }
    let p = force_x.hypot(force_z);
    let alpha = p * length * length / ei;
    let straight = ElasticaTip {
        position: Vector3::new(0.0, 0.0, length),
        angle: 0.0,
    };
    if force_x == 0.0 {
        if force_z >= 0.0 || alpha < 0.25 * std::f64::consts::PI.powi(2) {
            return Ok(straight);
        }
        return Err(ReferenceError::InvalidInput(
            "axial compression above the Euler load has several equilibria",
        ));
    }
    let mirror = force_x.signum();
    let dir = Direction::new(force_x.abs(), force_z);
    let beta = dir.beta;
    let sqrt_alpha = alpha.sqrt();
    let theta_of = |sigma: f64| beta / (1.0 + sigma.exp());
    let psi_of = |sigma: f64| beta / (1.0 + (-sigma).exp());
    let residual = |sigma: f64| branch(&dir, theta_of(sigma), psi_of(sigma)).f_comp - sqrt_alpha;
    let sigma = brent(residual, -300.0, 300.0, 1e-15, "elastica tip angle")?;
    let (theta_l, psi_l) = (theta_of(sigma), psi_of(sigma));
    let br = branch(&dir, theta_l, psi_l);
    let scale = length / sqrt_alpha; // √(EI/P)
    let a = scale * br.a_scaled;
    let b = -2.0 * scale * br.k_cos_phi0;
    let x = a * dir.sin + b * dir.cos;
    let z = a * dir.cos - b * dir.sin;
    Ok(ElasticaTip {
        position: Vector3::new(mirror * x, 0.0, z),
        angle: mirror * theta_l,
    })
}

/// Tip of a cantilever under a pure tip moment `moment_y` about `+y`.
///
/// The moment is constant along the rod, so the curvature is `κ = M/EI` and
/// the rod is a circular arc: with `φ = M L/EI`, `ρ = EI/M`,
///
/// ```text
/// tip = (ρ (1 − cos φ), 0, ρ sin φ) = L (2 sin²(φ/2)/φ, 0, sin φ/φ),   angle = φ.
/// ```
///
/// The second form is evaluated (with a Taylor series for `|φ| < 1e-4`) so
/// that `M → 0` is exact.  Half circle: `φ = π`; full circle: `φ = 2π`.
pub fn pure_moment_circle(length: f64, ei: f64, moment_y: f64) -> RefResult<ElasticaTip> {
    if !(length > 0.0 && ei > 0.0 && length.is_finite() && ei.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "length and EI must be positive",
        ));
    }
    if !moment_y.is_finite() {
        return Err(ReferenceError::InvalidInput("moment must be finite"));
    }
    let phi = moment_y * length / ei;
    let (sx, sz) = if phi.abs() < 1e-4 {
        let p2 = phi * phi;
        // 2 sin²(φ/2)/φ = (1 − cos φ)/φ = φ/2 − φ³/24 + φ⁵/720;  sin φ/φ = 1 − φ²/6 + φ⁴/120.
        (
            phi * (0.5 - p2 / 24.0 + p2 * p2 / 720.0),
            1.0 - p2 / 6.0 + p2 * p2 / 120.0,
        )
    } else {
        let h = (0.5 * phi).sin();
        (2.0 * h * h / phi, phi.sin() / phi)
    };
    Ok(ElasticaTip {
        position: Vector3::new(length * sx, 0.0, length * sz),
        angle: phi,
    })
}
