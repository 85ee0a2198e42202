//! High-resolution shooting solution of the static 3D Kirchhoff rod.
//!
//! Inextensible, unshearable rod, straight along body `d3` when unloaded, with
//! principal stiffnesses `K = diag(EI_xx, EI_yy, GJ)` about the body axes; or, with
//! [`Rod::with_strains`], Reissner's extensible and shearable rod (Reissner 1972; Simo
//! 1985), whose centreline strain is `v = e3 + C Rᵀ n` with the strain compliances
//! `C = diag(1/GA_x, 1/GA_y, 1/EA)`.
//! State along the (undeformed) arc length `s` (Antman, *Nonlinear Problems of
//! Elasticity*, ch. 8):
//!
//! ```text
//! p' = R v,    v = e3 + C Rᵀ n  (C = 0: Kirchhoff),
//! R' = R hat(u),   u = K⁻¹ Rᵀ m,
//! n' = −q,     m' = −p' × n,    (∫p)' = p,
//! p(0) = 0,    R(0) = I,
//! ```
//!
//! with `q` a uniform distributed force per unit length (world, e.g. `ρ A g`).
//! `n`, `m` are the internal force and moment (world components, moment about
//! `p(s)`), so `n(L)`, `m(L)` equal the dead tip load.  The auxiliary state
//! `∫p ds` gives the moment of the distributed load about the base for the
//! statics check.
//!
//! Integration: classical RK4 with `N` fixed steps; the attitude is a unit
//! quaternion (`q̇ = ½ q ⊗ (0, u)`) renormalised after every step (a smooth
//! projection, so the method keeps order 4 and an asymptotic error expansion
//! in `h⁴, h⁵, …`).  The result at `N` and `N/2` steps is Richardson
//! extrapolated (`(16 y_N − y_{N/2})/15`, rotations extrapolated on the group
//! through `R_N exp(log(R_{N/2}ᵀ R_N)/15)`), and the size of the correction is
//! reported as an error estimate.
//!
//! Shooting: multiple shooting over `S` segments (default 8) with unknown
//! base force/moment and interior node states, Newton's method with a
//! finite-difference Jacobian, and load continuation from the straight rod;
//! see [`crate::shooting`].  Default resolution: 2048 fine RK4 steps in total
//! (extrapolated with 1024), giving tip errors of ~1e-14 L for the planar
//! elastica up to `α = 100` and for the 1.5-turn helix (measured in the
//! self-check).

use crate::{rotation_vector, RefResult, ReferenceError};
use nalgebra::{Quaternion, Rotation3, SVector, UnitQuaternion, Vector3, Vector4, Vector6};

type State = SVector<f64, 16>;

/// Rod geometry and stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rod {
    /// Length `L` (m).
    pub length: f64,
    /// `(EI_xx, EI_yy, GJ)` about the body axes `d1, d2, d3` (N·m²).
    pub stiffness: Vector3<f64>,
    /// `(1/GA_x, 1/GA_y, 1/EA)` (1/N): shear along `d1`, `d2` and extension along `d3`
    /// per unit force; zero for the inextensible, unshearable Kirchhoff rod.
    pub strain_compliance: Vector3<f64>,
}

impl Rod {
    /// Rod with principal stiffnesses `EI_xx`, `EI_yy` (bending about body x, y)
    /// and `GJ` (torsion about the tangent).
    pub fn new(length: f64, ei_xx: f64, ei_yy: f64, gj: f64) -> RefResult<Self> {
        let ok = |v: f64| v > 0.0 && v.is_finite();
        if !(ok(length) && ok(ei_xx) && ok(ei_yy) && ok(gj)) {
            return Err(ReferenceError::InvalidInput(
                "rod length and stiffnesses must be positive",
            ));
        }
        Ok(Self {
            length,
            stiffness: Vector3::new(ei_xx, ei_yy, gj),
            strain_compliance: Vector3::zeros(),
        })
    }

    /// The same rod made extensible (axial stiffness `EA`) and shearable (shear
    /// stiffnesses `GA_x`, `GA_y`, e.g. κGA with Timoshenko's coefficient κ), in N;
    /// `f64::INFINITY` keeps that strain rigid.
    pub fn with_strains(self, ea: f64, ga_x: f64, ga_y: f64) -> RefResult<Self> {
        if ![ea, ga_x, ga_y].iter().all(|v| *v > 0.0 && !v.is_nan()) {
            return Err(ReferenceError::InvalidInput(
                "EA, GA_x and GA_y must be positive (infinite for a rigid strain)",
            ));
        }
        Ok(Self {
            strain_compliance: Vector3::new(1.0 / ga_x, 1.0 / ga_y, 1.0 / ea),
            ..self
        })
    }

    /// Isotropic rod `EI_xx = EI_yy = EI`.
    pub fn isotropic(length: f64, ei: f64, gj: f64) -> RefResult<Self> {
        Self::new(length, ei, ei, gj)
    }

    /// Reference bending stiffness `(EI_xx + EI_yy)/2` used for
    /// non-dimensionalisation.
    pub fn ei_ref(&self) -> f64 {
        0.5 * (self.stiffness.x + self.stiffness.y)
    }
}

/// Rod state at one arc length: pose, internal force and moment, and the
/// running integral `∫ p ds` from the clamp (or from a segment start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodState {
    /// `p(s)`.
    pub position: Vector3<f64>,
    /// `R(s)` as a unit quaternion.
    pub rotation: UnitQuaternion<f64>,
    /// Internal force `n(s)`.
    pub force: Vector3<f64>,
    /// Internal moment `m(s)` about `p(s)`.
    pub moment: Vector3<f64>,
    /// `∫ p ds` accumulated over the integrated interval.
    pub first_moment: Vector3<f64>,
}

impl RodState {
    /// Clamp state `p = 0`, `R = I` with base internal force and moment.
    pub fn clamp(n0: Vector3<f64>, m0: Vector3<f64>) -> Self {
        Self {
            position: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
            force: n0,
            moment: m0,
            first_moment: Vector3::zeros(),
        }
    }
}

/// Discretisation and convergence controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootOptions {
    /// Fine RK4 steps over the whole rod (each segment uses `steps/segments`,
    /// rounded up to even, Richardson-extrapolated with half as many).
    pub steps: usize,
    /// Coarse RK4 steps over the whole rod, for continuation and the Jacobian.
    pub coarse_steps: usize,
    /// Number of multiple-shooting segments (1 = simple shooting).
    pub segments: usize,
    /// Convergence tolerance on the dimensionless residual, relative to
    /// `max(1, |z|)` where `z` are the dimensionless base unknowns
    /// (`n(0) L²/EI`, `m(0) L/EI`).  Solutions are rejected above `1000×` this.
    pub tolerance: f64,
}

impl Default for ShootOptions {
    fn default() -> Self {
        Self {
            steps: 2048,
            coarse_steps: 128,
            segments: 8,
            tolerance: 1e-13,
        }
    }
}

/// Converged shooting solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KirchhoffSolution {
    /// Tip position `p(L)`.
    pub tip_position: Vector3<f64>,
    /// Tip rotation `R(L)` (columns: body axes in world).
    pub tip_rotation: Rotation3<f64>,
    /// Internal force at the tip `n(L)` (= applied dead tip force).
    pub tip_force: Vector3<f64>,
    /// Internal moment at the tip `m(L)` (= applied dead tip moment).
    pub tip_moment: Vector3<f64>,
    /// Reaction force applied by the clamp to the rod, `−n(0)`.
    pub base_force: Vector3<f64>,
    /// Reaction moment applied by the clamp to the rod about the origin, `−m(0)`.
    pub base_moment: Vector3<f64>,
    /// `∫₀ᴸ p ds` (for the moment of a distributed load).
    pub first_moment: Vector3<f64>,
    /// Size of the Richardson correction of `p(L)` summed over segments (m):
    /// a conservative bound on the error of the un-extrapolated fine result;
    /// the extrapolated result is typically orders of magnitude better.
    pub error_estimate: f64,
    /// Final dimensionless residual norm.
    pub residual: f64,
}

fn derivative(rod: &Rod, inv_k: &Vector3<f64>, q_dist: &Vector3<f64>, y: &State) -> State {
    let quat = Quaternion::from(Vector4::new(y[3], y[4], y[5], y[6]));
    let rot = UnitQuaternion::new_normalize(quat).to_rotation_matrix();
    let n = Vector3::new(y[7], y[8], y[9]);
    let m = Vector3::new(y[10], y[11], y[12]);
    // p' = R (e3 + C Rᵀ n)
    let strain = Vector3::z() + rod.strain_compliance.component_mul(&(rot.inverse() * n));
    let t = rot * strain;
    let u = inv_k.component_mul(&(rot.inverse() * m));
    let dq = quat * Quaternion::from_imag(u) * 0.5;
    let dm = -t.cross(&n);
    let mut d = State::zeros();
    d.fixed_rows_mut::<3>(0).copy_from(&t);
    d.fixed_rows_mut::<4>(3).copy_from(&dq.coords);
    d.fixed_rows_mut::<3>(7).copy_from(&(-q_dist));
    d.fixed_rows_mut::<3>(10).copy_from(&dm);
    d.fixed_rows_mut::<3>(13).copy_from(&y.fixed_rows::<3>(0));
    d
}

/// Integrates `steps` RK4 steps over an interval of length `length`
/// starting from `start` (the returned `first_moment` is the integral over
/// this interval only).
pub fn integrate_segment(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    start: &RodState,
    length: f64,
    steps: usize,
) -> RodState {
    let inv_k = rod.stiffness.map(|v| 1.0 / v);
    let steps = steps.max(1);
    let h = length / steps as f64;
    let mut y = State::zeros();
    y.fixed_rows_mut::<3>(0).copy_from(&start.position);
    y.fixed_rows_mut::<4>(3).copy_from(&start.rotation.coords);
    y.fixed_rows_mut::<3>(7).copy_from(&start.force);
    y.fixed_rows_mut::<3>(10).copy_from(&start.moment);
    for _ in 0..steps {
        let k1 = derivative(rod, &inv_k, q_dist, &y);
        let k2 = derivative(rod, &inv_k, q_dist, &(y + k1 * (0.5 * h)));
        let k3 = derivative(rod, &inv_k, q_dist, &(y + k2 * (0.5 * h)));
        let k4 = derivative(rod, &inv_k, q_dist, &(y + k3 * h));
        y += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let qn = y.fixed_rows::<4>(3).normalize();
        y.fixed_rows_mut::<4>(3).copy_from(&qn);
    }
    let v3 = |i: usize| Vector3::new(y[i], y[i + 1], y[i + 2]);
    RodState {
        position: v3(0),
        rotation: UnitQuaternion::new_normalize(Quaternion::from(Vector4::new(
            y[3], y[4], y[5], y[6],
        ))),
        force: v3(7),
        moment: v3(10),
        first_moment: v3(13),
    }
}

/// [`integrate_segment`] with `steps` and `steps/2` RK4 steps, Richardson
/// extrapolated; also returns the size of the position correction.
pub fn integrate_segment_extrapolated(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    start: &RodState,
    length: f64,
    steps: usize,
) -> (RodState, f64) {
    let fine_steps = steps.max(2);
    let fine = integrate_segment(rod, q_dist, start, length, fine_steps);
    let coarse = integrate_segment(rod, q_dist, start, length, fine_steps / 2);
    let ex = |f: Vector3<f64>, c: Vector3<f64>| f + (f - c) / 15.0;
    let delta = rotation_vector(&(coarse.rotation.inverse() * fine.rotation));
    let end = RodState {
        position: ex(fine.position, coarse.position),
        rotation: fine.rotation * UnitQuaternion::from_scaled_axis(delta / 15.0),
        force: ex(fine.force, coarse.force),
        moment: ex(fine.moment, coarse.moment),
        first_moment: ex(fine.first_moment, coarse.first_moment),
    };
    (end, (fine.position - coarse.position).norm() / 15.0)
}

/// Single forward integration of the whole rod from the clamp with base
/// internal force `n0` and moment `m0` (`steps` RK4 steps, no extrapolation).
pub fn integrate(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    n0: &Vector3<f64>,
    m0: &Vector3<f64>,
    steps: usize,
) -> RodState {
    integrate_segment(rod, q_dist, &RodState::clamp(*n0, *m0), rod.length, steps)
}

/// The centreline `p(s_k)`, `s_k = k L/points` (`k = 0 … points`), of the rod whose clamp
/// carries the internal force `n0` and moment `m0` (a solved problem's `−base_force` and
/// `−base_moment`; for a tip load `(m, f)` alone, `n0 = f`, `m0 = m + p(L) × f`): one
/// forward integration, `steps` RK4 steps per interval, Richardson-extrapolated with
/// `steps/2` (see [`integrate_segment_extrapolated`]).
pub fn centreline(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    n0: &Vector3<f64>,
    m0: &Vector3<f64>,
    points: usize,
    steps: usize,
) -> Vec<Vector3<f64>> {
    let points = points.max(1);
    let h = rod.length / points as f64;
    let mut state = RodState::clamp(*n0, *m0);
    let mut out = Vec::with_capacity(points + 1);
    out.push(state.position);
    for _ in 0..points {
        state = integrate_segment_extrapolated(rod, q_dist, &state, h, steps).0;
        out.push(state.position);
    }
    out
}

/// Dimensionless residual of a shooting problem: `(λ, end state) → r ∈ ℝ⁶`.
/// It must vanish at the solution for load factor `λ` and be scaled so that
/// unit changes are comparable (lengths over `L`, forces over `EI/L²`,
/// moments over `EI/L`, angles in radians).
pub type Residual<'a> = &'a dyn Fn(f64, &RodState) -> Vector6<f64>;

/// Generic shooting solve: finds `n(0), m(0)` with `residual(1, end) = 0`.
///
/// `q_dist` is the distributed force (scaled by `λ` during continuation);
/// `linear_guess = (n(0), m(0))` per unit load factor from linear theory
/// (the continuation starts from the unloaded straight rod at `λ = 0`).
pub fn shoot(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    linear_guess: (Vector3<f64>, Vector3<f64>),
    residual: Residual<'_>,
    opts: &ShootOptions,
) -> RefResult<KirchhoffSolution> {
    if opts.steps < 2 || opts.coarse_steps < 1 || opts.segments < 1 {
        return Err(ReferenceError::InvalidInput(
            "need steps ≥ 2, coarse_steps ≥ 1, segments ≥ 1",
        ));
    }
    let (l, e) = (rod.length, rod.ei_ref());
    let mut guess = Vector6::zeros();
    guess
        .fixed_rows_mut::<3>(0)
        .copy_from(&(linear_guess.0 * (l * l / e)));
    guess
        .fixed_rows_mut::<3>(3)
        .copy_from(&(linear_guess.1 * (l / e)));
    crate::shooting::solve(rod, q_dist, guess, residual, opts)
}

/// Dead tip force `tip_force`, dead tip moment `tip_moment` (about the tip
/// point) and uniform distributed force `q_dist` (N/m), all world components;
/// default resolution.  Base guess from the straight configuration:
/// `n(0) = f + qL`, `m(0) = M + L e3 × f + (L²/2) e3 × q`.
///
/// The load continuation follows the equilibrium branch connected to the
/// unloaded straight rod; it returns `NoConvergence` if that branch has a
/// limit point before full load (snap-through) and, at a bifurcation of the
/// straight state (e.g. a purely axial compression above the Euler load),
/// stays on the trivial branch.
pub fn solve_load(
    rod: &Rod,
    tip_force: &Vector3<f64>,
    tip_moment: &Vector3<f64>,
    q_dist: &Vector3<f64>,
) -> RefResult<KirchhoffSolution> {
    solve_load_with(rod, tip_force, tip_moment, q_dist, &ShootOptions::default())
}

/// [`solve_load`] with explicit options.
pub fn solve_load_with(
    rod: &Rod,
    tip_force: &Vector3<f64>,
    tip_moment: &Vector3<f64>,
    q_dist: &Vector3<f64>,
    opts: &ShootOptions,
) -> RefResult<KirchhoffSolution> {
    let (l, e) = (rod.length, rod.ei_ref());
    let (f, m) = (*tip_force, *tip_moment);
    let residual = move |lambda: f64, end: &RodState| {
        let rf = (end.force - f * lambda) * (l * l / e);
        let rm = (end.moment - m * lambda) * (l / e);
        Vector6::new(rf.x, rf.y, rf.z, rm.x, rm.y, rm.z)
    };
    let e3 = Vector3::z();
    let n0 = f + q_dist * l;
    let m0 = m + e3.cross(&f) * l + e3.cross(q_dist) * (0.5 * l * l);
    shoot(rod, q_dist, (n0, m0), &residual, opts)
}

/// Planar fixed–guided rod solved as a Kirchhoff BVP: clamp at the origin,
/// far end with `R(L) = I` (tangent parallel to `+z`), `x(L) = offset_x`,
/// `y(L) = 0` and zero axial force `n_z(L) = 0` (frictionless guide).
/// Bending in x–z uses `EI_yy`.  Linear guess: `n(0) = (12 EI d/L³, 0, 0)`,
/// `m(0) = (0, 6 EI d/L², 0)`.
pub fn solve_fixed_guided(
    rod: &Rod,
    offset_x: f64,
    opts: &ShootOptions,
) -> RefResult<KirchhoffSolution> {
    let (l, e) = (rod.length, rod.ei_ref());
    let residual = move |lambda: f64, end: &RodState| {
        let rv = rotation_vector(&end.rotation);
        Vector6::new(
            (end.position.x - lambda * offset_x) / l,
            end.position.y / l,
            end.force.z * l * l / e,
            rv.x,
            rv.y,
            rv.z,
        )
    };
    let ei = rod.stiffness.y;
    let n0 = Vector3::new(12.0 * ei * offset_x / l.powi(3), 0.0, 0.0);
    let m0 = Vector3::new(0.0, 6.0 * ei * offset_x / (l * l), 0.0);
    shoot(rod, &Vector3::zeros(), (n0, m0), &residual, opts)
}
