//! Elliptic integrals.
//!
//! Carlson's symmetric integrals (B. C. Carlson, "Numerical computation of
//! real or complex elliptic integrals", Numer. Algorithms 10 (1995) 13–26;
//! also DLMF §19.36):
//!
//! ```text
//! R_F(x,y,z) = ½ ∫₀^∞ dt / √((t+x)(t+y)(t+z))
//! R_D(x,y,z) = 3/2 ∫₀^∞ dt / (√((t+x)(t+y)) (t+z)^{3/2})
//! ```
//!
//! evaluated by the duplication theorem followed by the fifth/seventh-order
//! Taylor expansion of Carlson (1995), Algorithms 1 and 4, with relative
//! truncation error below `r = 1e-16`.
//!
//! Legendre's incomplete integrals (modulus `k`, `Δ(φ) = √(1 − k² sin²φ)`,
//! DLMF 19.25.5 and 19.25.9):
//!
//! ```text
//! F(φ,k) = sin φ · R_F(cos²φ, Δ², 1)
//! E(φ,k) = sin φ · R_F(cos²φ, Δ², 1) − (k²/3) sin³φ · R_D(cos²φ, Δ², 1)
//! ```
//!
//! The complete integrals are also provided by the arithmetic–geometric mean
//! (DLMF 19.8.1 and 19.8.6), an independent algorithm used to cross-check the
//! Carlson implementation.

/// Relative truncation tolerance of the Carlson series.
const CARLSON_R: f64 = 1e-16;

/// Carlson's `R_F(x, y, z)` for `x, y, z ≥ 0`, at most one of them zero.
///
/// Returns `NaN` for invalid arguments (negative, or two zeros).
pub fn carlson_rf(x: f64, y: f64, z: f64) -> f64 {
    if x < 0.0 || y < 0.0 || z < 0.0 || [x, y, z].iter().filter(|v| **v == 0.0).count() > 1 {
        return f64::NAN;
    }
    let a0 = (x + y + z) / 3.0;
    let q =
        (3.0 * CARLSON_R).powf(-1.0 / 6.0) * (a0 - x).abs().max((a0 - y).abs()).max((a0 - z).abs());
    let (mut xm, mut ym, mut zm, mut am) = (x, y, z, a0);
    let mut pow4 = 1.0; // 4^{-m}
    for _ in 0..200 {
        if pow4 * q < am.abs() {
            break;
        }
        let (sx, sy, sz) = (xm.sqrt(), ym.sqrt(), zm.sqrt());
        let lambda = sx * sy + sx * sz + sy * sz;
        xm = 0.25 * (xm + lambda);
        ym = 0.25 * (ym + lambda);
        zm = 0.25 * (zm + lambda);
        am = 0.25 * (am + lambda);
        pow4 *= 0.25;
    }
    let xx = (a0 - x) * pow4 / am;
    let yy = (a0 - y) * pow4 / am;
    let zz = -xx - yy;
    let e2 = xx * yy - zz * zz;
    let e3 = xx * yy * zz;
    (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0) / am.sqrt()
}

/// Carlson's `R_D(x, y, z)` for `x, y ≥ 0` (not both zero) and `z > 0`.
///
/// Returns `NaN` for invalid arguments.
pub fn carlson_rd(x: f64, y: f64, z: f64) -> f64 {
    if x < 0.0 || y < 0.0 || z <= 0.0 || (x == 0.0 && y == 0.0) {
        return f64::NAN;
    }
    let a0 = (x + y + 3.0 * z) / 5.0;
    let q = (0.25 * CARLSON_R).powf(-1.0 / 6.0)
        * (a0 - x).abs().max((a0 - y).abs()).max((a0 - z).abs());
    let (mut xm, mut ym, mut zm, mut am) = (x, y, z, a0);
    let mut pow4 = 1.0;
    let mut sum = 0.0;
    for _ in 0..200 {
        if pow4 * q < am.abs() {
            break;
        }
        let (sx, sy, sz) = (xm.sqrt(), ym.sqrt(), zm.sqrt());
        let lambda = sx * sy + sx * sz + sy * sz;
        sum += pow4 / (sz * (zm + lambda));
        xm = 0.25 * (xm + lambda);
        ym = 0.25 * (ym + lambda);
        zm = 0.25 * (zm + lambda);
        am = 0.25 * (am + lambda);
        pow4 *= 0.25;
    }
    let xx = (a0 - x) * pow4 / am;
    let yy = (a0 - y) * pow4 / am;
    let zz = -(xx + yy) / 3.0;
    let xy = xx * yy;
    let z2 = zz * zz;
    let e2 = xy - 6.0 * z2;
    let e3 = (3.0 * xy - 8.0 * z2) * zz;
    let e4 = 3.0 * (xy - z2) * z2;
    let e5 = xy * z2 * zz;
    let series = 1.0 - 3.0 * e2 / 14.0 + e3 / 6.0 + 9.0 * e2 * e2 / 88.0
        - 3.0 * e4 / 22.0
        - 9.0 * e2 * e3 / 52.0
        + 3.0 * e5 / 26.0;
    pow4 * series / (am * am.sqrt()) + 3.0 * sum
}

/// `R_F(1 − u, 1 − v, 1) − 1` without cancellation for small `u, v ≥ 0`.
///
/// For `max(u, v) ≤ 1e-3` Carlson's series is used without duplication
/// (`A = 1 − (u+v)/3`, `X = (2u − v)/(3A)`, `Y = (2v − u)/(3A)`; the neglected
/// sixth-order terms are below `1e-18`), with `A^{-1/2} − 1` from
/// `expm1`/`ln_1p`; otherwise `R_F − 1` is evaluated directly.
pub fn carlson_rf_minus_one(u: f64, v: f64) -> f64 {
    if u.max(v) > 1e-3 {
        return carlson_rf(1.0 - u, 1.0 - v, 1.0) - 1.0;
    }
    let a = 1.0 - (u + v) / 3.0;
    let xx = (2.0 * u - v) / (3.0 * a);
    let yy = (2.0 * v - u) / (3.0 * a);
    let zz = -xx - yy;
    let e2 = xx * yy - zz * zz;
    let e3 = xx * yy * zz;
    let sigma = -e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0;
    let tau = (-0.5 * (-(u + v) / 3.0).ln_1p()).exp_m1();
    tau + sigma + tau * sigma
}

/// Legendre `F(φ,k)` and `E(φ,k)` from the already-computed quantities
/// `sin φ`, `cos φ`, `Δ² = 1 − k² sin²φ` and `k²`.
///
/// Passing the parts rather than `φ` lets callers evaluate `cos φ` and `Δ`
/// without cancellation (e.g. when `φ → π/2` and `k → 1`).
pub fn legendre_fe_from_parts(sin_phi: f64, cos_phi: f64, delta_sq: f64, k_sq: f64) -> (f64, f64) {
    let c2 = cos_phi * cos_phi;
    let rf = carlson_rf(c2, delta_sq, 1.0);
    let rd = carlson_rd(c2, delta_sq, 1.0);
    let f = sin_phi * rf;
    let e = f - k_sq / 3.0 * sin_phi * sin_phi * sin_phi * rd;
    (f, e)
}

/// Incomplete integral of the first kind `F(φ,k) = ∫₀^φ dϑ/√(1 − k² sin²ϑ)`,
/// `|φ| ≤ π/2`, `0 ≤ k ≤ 1` (`k = 1` only for `|φ| < π/2`).
pub fn ellip_f(phi: f64, k: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    legendre_fe_from_parts(s, c, 1.0 - k * k * s * s, k * k).0
}

/// Incomplete integral of the second kind `E(φ,k) = ∫₀^φ √(1 − k² sin²ϑ) dϑ`,
/// `|φ| ≤ π/2`, `0 ≤ k ≤ 1`.
pub fn ellip_e(phi: f64, k: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    legendre_fe_from_parts(s, c, 1.0 - k * k * s * s, k * k).1
}

/// Complete integrals `(K(k), E(k))` via Carlson, from the complementary
/// modulus `k' = √(1 − k²)` (pass `k'` to keep precision when `k → 1`):
/// `K = R_F(0, k'², 1)`, `E = K − (k²/3) R_D(0, k'², 1)`.
pub fn complete_carlson(k_prime: f64) -> (f64, f64) {
    let kp2 = k_prime * k_prime;
    let k2 = 1.0 - kp2;
    let kk = carlson_rf(0.0, kp2, 1.0);
    (kk, kk - k2 / 3.0 * carlson_rd(0.0, kp2, 1.0))
}

/// Complete integrals `(K(k), E(k))` by the arithmetic–geometric mean
/// (independent of Carlson's algorithm):
///
/// ```text
/// a₀ = 1, b₀ = k', c₀ = k = √(1 − k'²);  a_{n+1} = (a_n+b_n)/2, b_{n+1} = √(a_n b_n), c_{n+1} = (a_n−b_n)/2
/// K = π / (2 a_∞),   E = K (1 − Σ_{n≥0} 2^{n−1} c_n²)
/// ```
///
/// Takes the complementary modulus `k'` (accurate for `k → 1`).
pub fn complete_agm(k_prime: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0_f64, k_prime);
    let mut c = (1.0 - k_prime * k_prime).sqrt();
    let mut sum = 0.5 * c * c;
    let mut pow2 = 0.5;
    for _ in 0..60 {
        if c.abs() < 1e-17 * a {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        a = an;
        b = bn;
        pow2 *= 2.0;
        sum += pow2 * c * c;
    }
    let kk = std::f64::consts::FRAC_PI_2 / a;
    (kk, kk * (1.0 - sum))
}
