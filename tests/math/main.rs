//! Identities of the screw algebra in `rodchain::math` (SO(3) and SE(3)): one test binary,
//! a module per concern (`so3`: hat, vee, exp, log; `series`: the small-angle switches;
//! `jacobians`: the left Jacobian and its derivative; `se3`: rigid motions).
//!
//! Every test is named as the claim it checks. Every tolerance carries an error estimate:
//! ε = 2.2e-16 is the f64 machine epsilon, "ulp-level" means a few ε times the size of the
//! quantities involved. A tolerance is always chosen well above the estimated rounding /
//! truncation error and well below the smallest effect it is meant to detect.
//!
//! Finite differences use the fourth-order central stencil
//! f′(0) ≈ [f(−2h) − 8f(−h) + 8f(h) − f(2h)] / (12h), whose error is
//! h⁴|f⁽⁵⁾|/30 (truncation) + 1.5·δf/h (rounding, δf the absolute error of one f evaluation).

mod support;

mod jacobians;
mod se3;
mod series;
mod so3;
