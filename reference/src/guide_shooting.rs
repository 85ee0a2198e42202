//! A planar rod through a frictionless guide at any axis angle, by shooting on the
//! elastica (the closed form in [`crate::guided`] is the case of a guide axis along +z).
//!
//! The inextensible planar rod of effective length l, clamped at the origin along +z,
//! passes through a guide at (x_g, z_g) with axis angle θ_g (the rod's tangent there); the
//! guide exerts no force along its axis, so the tip force is F = f n_g with
//! n_g = (cos θ_g, 0, −sin θ_g), plus the couple that holds the tangent. With the tangent
//! angle θ(s) and the internal moment m(s) (about +y):
//!
//! x′ = sin θ, z′ = cos θ, θ′ = m/EI, m′ = −(cos θ F_x − sin θ F_z),
//!
//! from x = z = θ = 0, m = m₀. The unknowns (f, m₀, l) solve x(l) = x_g, z(l) = z_g,
//! θ(l) = θ_g: Newton's method with a central-difference Jacobian, RK4 with 4000 steps
//! (error ~ (l/4000)⁴·|θ''''|, far below 1e-10).
//!
//! Checked (`selfcheck::closed_forms`) against [`crate::guided::fixed_guided_through`].

use nalgebra::{Matrix3, Vector3};

use crate::{RefResult, ReferenceError};

/// The end (x, z, θ) of the shot with force amplitude f, base moment m₀ and length l.
fn shoot(ei: f64, theta_g: f64, f: f64, m0: f64, l: f64) -> Vector3<f64> {
    let (fx, fz) = (f * theta_g.cos(), -f * theta_g.sin());
    let rhs = |y: &[f64; 4]| {
        let (_, _, th, m) = (y[0], y[1], y[2], y[3]);
        [th.sin(), th.cos(), m / ei, -(th.cos() * fx - th.sin() * fz)]
    };
    let steps = 4000;
    let h = l / steps as f64;
    let mut y = [0.0, 0.0, 0.0, m0];
    let add = |a: &[f64; 4], b: &[f64; 4], s: f64| {
        [
            a[0] + s * b[0],
            a[1] + s * b[1],
            a[2] + s * b[2],
            a[3] + s * b[3],
        ]
    };
    for _ in 0..steps {
        let k1 = rhs(&y);
        let k2 = rhs(&add(&y, &k1, 0.5 * h));
        let k3 = rhs(&add(&y, &k2, 0.5 * h));
        let k4 = rhs(&add(&y, &k3, h));
        for i in 0..4 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    Vector3::new(y[0], y[1], y[2])
}

/// The effective length l \[m\] and the guide's force f \[N\] on the rod along
/// n_g = (cos θ_g, 0, −sin θ_g), for a guide at (x_g, z_g) \[m\] with axis angle θ_g \[rad\]
/// and bending stiffness `ei` \[N·m²\], from the initial guess (f, m₀, l) = `guess`.
pub fn guided_length(
    ei: f64,
    x_g: f64,
    z_g: f64,
    theta_g: f64,
    guess: Vector3<f64>,
) -> RefResult<(f64, f64)> {
    let finite = x_g.is_finite() && z_g.is_finite() && theta_g.is_finite();
    if !(ei > 0.0 && finite && guess.iter().all(|g| g.is_finite()) && guess.z > 0.0) {
        return Err(ReferenceError::InvalidInput(
            "guide shooting: EI > 0, a finite guide pose and guess, a positive length",
        ));
    }
    let target = Vector3::new(x_g, z_g, theta_g);
    let residual = |u: &Vector3<f64>| shoot(ei, theta_g, u.x, u.y, u.z) - target;
    let mut u = guess;
    for _ in 0..50 {
        let r = residual(&u);
        if r.norm() < 1e-13 {
            break;
        }
        let mut jac = Matrix3::zeros();
        for j in 0..3 {
            let h = 1e-6 * (1.0 + u[j].abs());
            let (mut up, mut um) = (u, u);
            up[j] += h;
            um[j] -= h;
            jac.set_column(j, &((residual(&up) - residual(&um)) / (2.0 * h)));
        }
        let step = jac.lu().solve(&r).ok_or(ReferenceError::NoConvergence(
            "guide shooting: singular Jacobian",
        ))?;
        u -= step;
    }
    if residual(&u).norm() < 1e-10 {
        Ok((u.z, u.x))
    } else {
        Err(ReferenceError::NoConvergence("guide shooting"))
    }
}
