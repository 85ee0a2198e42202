//! Independent equilibria of clamped rods by shooting: the Kirchhoff (or Reissner) rod of the
//! `rodchain-reference` crate integrated from its base (RK4, Richardson-extrapolated), and
//! Newton's method on the base's unknown internal force and moment until the tip conditions
//! hold. No code of the solver is used; a guess (e.g. the chain's own base wrench) only
//! chooses which equilibrium Newton converges to.
//!
//! Frames: each rod has its base frame B in the world W (the rod straight along B's +z);
//! the reference crate integrates in B. n(s), m(s) are the internal force and moment that
//! the part beyond s applies to the part before it (moment about p(s)): at the tip they are
//! the wrench the tip's holder applies to the rod.
#![allow(dead_code, reason = "shared by examples and tests; each uses part")]

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain_reference::kirchhoff::{
    self, integrate_segment, integrate_segment_extrapolated, RodState,
};

/// RK4 steps over a rod for residuals (Richardson-extrapolated with half as many): the
/// reference crate's default resolution, ~1e-14 L on its elastica checks.
pub const FINE_STEPS: usize = 2048;
/// RK4 steps for the finite-difference Jacobian (its error only slows Newton down).
pub const COARSE_STEPS: usize = 128;

/// One rod of a shooting problem.
#[derive(Clone, Copy, Debug)]
pub struct ShotRod {
    /// Length, bending, torsion and (for Reissner) strain compliances.
    pub rod: kirchhoff::Rod,
    /// W_from_B.
    pub world_from_base: Isometry3<f64>,
    /// The distributed force per unit length in W \[N/m\] (ρAg).
    pub weight_per_length: Vector3<f64>,
}

/// A rod's tip: its pose in W and the wrench its holder applies to it (W axes, moment about
/// the tip point).
#[derive(Clone, Copy, Debug)]
pub struct ShotTip {
    /// W_from_T.
    pub pose: Isometry3<f64>,
    /// n(L) \[N\].
    pub force: Vector3<f64>,
    /// m(L) \[N·m\].
    pub moment: Vector3<f64>,
}

impl ShotRod {
    /// The scale of forces, EI/L² \[N\], and of moments, EI/L \[N·m\].
    pub fn scales(&self) -> (f64, f64) {
        let (l, e) = (self.rod.length, self.rod.ei_ref());
        (e / (l * l), e / l)
    }

    /// The tip, integrated from the base's internal force `n0` and moment `m0` (W axes; the
    /// base's reaction on the rod is their negative), with `steps` RK4 steps (`fine`: the
    /// extrapolated pair `steps`, `steps/2`).
    pub fn tip(&self, n0: &Vector3<f64>, m0: &Vector3<f64>, steps: usize, fine: bool) -> ShotTip {
        let r = self.world_from_base.rotation;
        let start = RodState::clamp(r.inverse() * n0, r.inverse() * m0);
        let q = r.inverse() * self.weight_per_length;
        let end = if fine {
            integrate_segment_extrapolated(&self.rod, &q, &start, self.rod.length, steps).0
        } else {
            integrate_segment(&self.rod, &q, &start, self.rod.length, steps)
        };
        let local = Isometry3::from_parts(Translation3::from(end.position), end.rotation);
        ShotTip {
            pose: self.world_from_base * local,
            force: r * end.force,
            moment: r * end.moment,
        }
    }

    /// The base's internal force and moment from the unknowns' six entries at `offset`
    /// (scaled by EI/L² and EI/L).
    pub fn base_of(&self, x: &DVector<f64>, offset: usize) -> (Vector3<f64>, Vector3<f64>) {
        let (fs, ms) = self.scales();
        let v = |o: usize| Vector3::new(x[o], x[o + 1], x[o + 2]);
        (v(offset) * fs, v(offset + 3) * ms)
    }

    /// The unknowns' six entries for a base reaction (the wrench the base applies to the
    /// rod, W axes, moment about the base point): n(0) = −force, m(0) = −moment.
    pub fn unknowns_of(&self, base_force: &Vector3<f64>, base_moment: &Vector3<f64>) -> [f64; 6] {
        let (fs, ms) = self.scales();
        let (n, m) = (-base_force / fs, -base_moment / ms);
        [n.x, n.y, n.z, m.x, m.y, m.z]
    }
}

/// The six-entry pose error of `got` against `want`: (p − p_want)/`length` and the rotation
/// vector of R_wantᵀ R.
pub fn pose_error(got: &Isometry3<f64>, want: &Isometry3<f64>, length: f64) -> [f64; 6] {
    let dp = (got.translation.vector - want.translation.vector) / length;
    let dr = (want.rotation.inverse() * got.rotation).scaled_axis();
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}

/// Newton's method on `residual(x, fine)` from `x0`, with a central-difference Jacobian of
/// the coarse residual; stops when the fine residual's norm is below `tolerance`.
pub fn newton(
    x0: DVector<f64>,
    residual: impl Fn(&DVector<f64>, bool) -> DVector<f64>,
    tolerance: f64,
) -> Result<(DVector<f64>, f64), String> {
    let mut x = x0;
    let mut best = f64::INFINITY;
    for _ in 0..60 {
        let r = residual(&x, true);
        let norm = r.norm();
        if !norm.is_finite() {
            return Err("a residual that is not finite".into());
        }
        best = best.min(norm);
        if norm < tolerance {
            return Ok((x, norm));
        }
        let n = x.len();
        let mut jac = DMatrix::zeros(r.len(), n);
        for c in 0..n {
            let h = 1e-6 * (1.0 + x[c].abs());
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[c] += h;
            xm[c] -= h;
            let col = (residual(&xp, false) - residual(&xm, false)) / (2.0 * h);
            jac.set_column(c, &col);
        }
        let dx = jac
            .lu()
            .solve(&(-&r))
            .ok_or("a singular shooting Jacobian")?;
        // a capped step keeps Newton near the guess's equilibrium
        let cap = (dx.amax() / 0.5).max(1.0);
        x += dx / cap;
    }
    Err(format!(
        "shooting did not converge (best residual {best:.3e})"
    ))
}

/// A clamped–clamped rod: the base's internal force and moment (W axes) that take the tip
/// to `world_from_tip`, by Newton from the guess `base_reaction` (the wrench the base applies
/// to the rod: force, moment about the base point). Returns the tip (its wrench is the
/// holder's on the rod) and the final residual.
pub fn clamped(
    rod: &ShotRod,
    world_from_tip: &Isometry3<f64>,
    base_reaction: (&Vector3<f64>, &Vector3<f64>),
) -> Result<(ShotTip, f64), String> {
    let x0 = DVector::from_row_slice(&rod.unknowns_of(base_reaction.0, base_reaction.1));
    let residual = |x: &DVector<f64>, fine: bool| {
        let (n0, m0) = rod.base_of(x, 0);
        let steps = if fine { FINE_STEPS } else { COARSE_STEPS };
        let tip = rod.tip(&n0, &m0, steps, fine);
        DVector::from_row_slice(&pose_error(&tip.pose, world_from_tip, rod.rod.length))
    };
    let (x, r) = newton(x0, residual, 1e-12)?;
    let (n0, m0) = rod.base_of(&x, 0);
    Ok((rod.tip(&n0, &m0, FINE_STEPS, true), r))
}

/// An isometry from a rotation and a translation.
pub fn pose(rotation: UnitQuaternion<f64>, translation: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(translation), rotation)
}
