//! Multiple-shooting Newton solver behind [`crate::kirchhoff::shoot`].
//!
//! The rod is split into `S` equal segments.  Unknowns (all dimensionless,
//! lengths over `L`, forces over `EI/L²`, moments over `EI/L`):
//!
//! * `z = (n(0), m(0))` at the clamp (6);
//! * the full state `X_j = (p, R, n, m)` at every interior node `s_j = jL/S`
//!   (12 each; rotations updated on the group, `R ← R exp(hat ζ)`).
//!
//! Residuals: continuity `Φ_j(X_j) ⊖ X_{j+1}` of each segment map (12 each,
//! rotation mismatch as `log(R_{j+1}ᵀ R_end)`) and the problem's own six end
//! conditions.  Splitting limits the growth of perturbations per segment
//! (for a rod aligned with a large tension the linearised solutions grow
//! like `exp(√(P/EI) s)`, which makes simple shooting converge to neighbouring
//! equilibria at `α = PL²/EI ≳ 100`).
//!
//! Newton's method uses a central finite-difference Jacobian on the coarse
//! grid (only the perturbed segment is re-integrated), adaptive load
//! continuation `λ: 0 → 1` with a secant predictor and steps of at most
//! `1/32`, and a final phase in which the residual is evaluated on the fine
//! Richardson-extrapolated grid with the coarse Jacobian (linear convergence
//! with a contraction factor of the order of the coarse discretisation error).

use crate::kirchhoff::{
    integrate_segment, integrate_segment_extrapolated, KirchhoffSolution, Residual, Rod, RodState,
    ShootOptions,
};
use crate::{rotation_vector, RefResult, ReferenceError};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3, Vector6};

/// Largest continuation step in the load factor.  Small steps with a secant
/// predictor keep Newton on the primary equilibrium branch (the one connected
/// to the unloaded straight rod).
const MAX_LOAD_STEP: f64 = 1.0 / 32.0;

#[derive(Debug, Clone)]
struct Unknowns {
    base: Vector6<f64>,
    nodes: Vec<RodState>,
}

struct Problem<'a> {
    rod: Rod,
    q: Vector3<f64>,
    residual: Residual<'a>,
    opts: ShootOptions,
    segments: usize,
    seg_len: f64,
    len: f64,
    ei: f64,
}

/// Solves the shooting problem (see the module documentation).
pub fn solve(
    rod: &Rod,
    q_dist: &Vector3<f64>,
    linear_guess: Vector6<f64>,
    residual: Residual<'_>,
    opts: &ShootOptions,
) -> RefResult<KirchhoffSolution> {
    let segments = opts.segments.max(1);
    Problem {
        rod: *rod,
        q: *q_dist,
        residual,
        opts: *opts,
        segments,
        seg_len: rod.length / segments as f64,
        len: rod.length,
        ei: rod.ei_ref(),
    }
    .solve(linear_guess)
}

impl Problem<'_> {
    fn size(&self) -> usize {
        6 + 12 * (self.segments - 1)
    }

    fn start(&self, u: &Unknowns, j: usize) -> RodState {
        if j == 0 {
            let (l, e) = (self.len, self.ei);
            RodState::clamp(
                u.base.fixed_rows::<3>(0) * (e / (l * l)),
                u.base.fixed_rows::<3>(3) * (e / l),
            )
        } else {
            RodState {
                first_moment: Vector3::zeros(),
                ..u.nodes[j - 1]
            }
        }
    }

    fn run_segment(&self, start: &RodState, lambda: f64, fine: bool) -> (RodState, f64) {
        let q = self.q * lambda;
        if fine {
            let per = self.opts.steps.div_ceil(self.segments).div_ceil(2) * 2;
            integrate_segment_extrapolated(&self.rod, &q, start, self.seg_len, per.max(2))
        } else {
            let per = self.opts.coarse_steps.div_ceil(self.segments).max(1);
            (
                integrate_segment(&self.rod, &q, start, self.seg_len, per),
                0.0,
            )
        }
    }

    fn run_all(&self, u: &Unknowns, lambda: f64, fine: bool) -> (Vec<RodState>, f64) {
        let mut err = 0.0;
        let ends = (0..self.segments)
            .map(|j| {
                let (e, de) = self.run_segment(&self.start(u, j), lambda, fine);
                err += de;
                e
            })
            .collect();
        (ends, err)
    }

    /// Tip state with `first_moment` summed over all segments.
    fn tip(&self, ends: &[RodState]) -> RodState {
        let total = ends.iter().map(|e| e.first_moment).sum();
        RodState {
            first_moment: total,
            ..ends[self.segments - 1]
        }
    }

    fn assemble(&self, u: &Unknowns, ends: &[RodState], lambda: f64) -> Option<DVector<f64>> {
        let (l, e) = (self.len, self.ei);
        let mut r = DVector::zeros(self.size());
        for (j, target) in u.nodes.iter().enumerate() {
            let end = &ends[j];
            let o = 12 * j;
            r.rows_mut(o, 3)
                .copy_from(&((end.position - target.position) / l));
            r.rows_mut(o + 3, 3).copy_from(&rotation_vector(
                &(target.rotation.inverse() * end.rotation),
            ));
            r.rows_mut(o + 6, 3)
                .copy_from(&((end.force - target.force) * (l * l / e)));
            r.rows_mut(o + 9, 3)
                .copy_from(&((end.moment - target.moment) * (l / e)));
        }
        let fin = (self.residual)(lambda, &self.tip(ends));
        r.rows_mut(12 * (self.segments - 1), 6).copy_from(&fin);
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn retract(&self, u: &Unknowns, dx: &DVector<f64>) -> Unknowns {
        let (l, e) = (self.len, self.ei);
        let v3 = |o: usize| Vector3::new(dx[o], dx[o + 1], dx[o + 2]);
        let mut out = u.clone();
        out.base += dx.rows(0, 6);
        for (j, node) in out.nodes.iter_mut().enumerate() {
            let o = 6 + 12 * j;
            node.position += v3(o) * l;
            node.rotation *= UnitQuaternion::from_scaled_axis(v3(o + 3));
            node.force += v3(o + 6) * (e / (l * l));
            node.moment += v3(o + 9) * (e / l);
        }
        out
    }

    /// Unknowns from the base values by one forward sweep (coarse grid).
    fn sweep(&self, base: Vector6<f64>, lambda: f64) -> Unknowns {
        let mut u = Unknowns {
            base,
            nodes: Vec::with_capacity(self.segments - 1),
        };
        for j in 0..self.segments - 1 {
            let end = self.run_segment(&self.start(&u, j), lambda, false).0;
            u.nodes.push(end);
        }
        u
    }

    /// Secant predictor `cur + t (cur − prev)` (geodesic for rotations).
    fn extrapolate(prev: &Unknowns, cur: &Unknowns, t: f64) -> Unknowns {
        let mut out = cur.clone();
        out.base += (cur.base - prev.base) * t;
        for (o, p) in out.nodes.iter_mut().zip(&prev.nodes) {
            o.position += (o.position - p.position) * t;
            o.force += (o.force - p.force) * t;
            o.moment += (o.moment - p.moment) * t;
            let d = rotation_vector(&(p.rotation.inverse() * o.rotation));
            o.rotation *= UnitQuaternion::from_scaled_axis(d * t);
        }
        out
    }

    fn jacobian(&self, u: &Unknowns, ends: &[RodState], lambda: f64) -> Option<DMatrix<f64>> {
        let n = self.size();
        let mut jac = DMatrix::zeros(n, n);
        for c in 0..n {
            let block = if c < 6 { 0 } else { 1 + (c - 6) / 12 };
            let h = if c < 6 {
                1e-6 * (1.0 + u.base[c].abs())
            } else {
                1e-6
            };
            let mut col = DVector::zeros(n);
            for sign in [1.0, -1.0] {
                let mut dx = DVector::zeros(n);
                dx[c] = sign * h;
                let up = self.retract(u, &dx);
                let mut ends_p = ends.to_vec();
                ends_p[block] = self.run_segment(&self.start(&up, block), lambda, false).0;
                col += self.assemble(&up, &ends_p, lambda)? * (sign / (2.0 * h));
            }
            jac.set_column(c, &col);
        }
        Some(jac)
    }

    /// Damped Newton on the coarse grid.
    fn coarse_newton(&self, u0: Unknowns, lambda: f64) -> Option<Unknowns> {
        let mut u = u0;
        let (mut ends, _) = self.run_all(&u, lambda, false);
        let mut r = self.assemble(&u, &ends, lambda)?;
        for _ in 0..12 {
            if r.norm() < 1e-11 * u.base.norm().max(1.0) {
                return Some(u);
            }
            let dx = self.jacobian(&u, &ends, lambda)?.lu().solve(&(-&r))?;
            let mut t = 1.0;
            loop {
                let ut = self.retract(&u, &(&dx * t));
                let (et, _) = self.run_all(&ut, lambda, false);
                if let Some(rt) = self.assemble(&ut, &et, lambda) {
                    if rt.norm() < (1.0 - 0.25 * t) * r.norm() {
                        (u, ends, r) = (ut, et, rt);
                        break;
                    }
                }
                t *= 0.5;
                if t < 1.0 / 64.0 {
                    return None;
                }
            }
        }
        None
    }

    fn solve(&self, linear_guess: Vector6<f64>) -> RefResult<KirchhoffSolution> {
        let (mut lambda, mut u) = (0.0, self.sweep(Vector6::zeros(), 0.0));
        let mut prev: Option<(f64, Unknowns)> = None;
        let mut step = MAX_LOAD_STEP;
        while lambda < 1.0 {
            let target = (lambda + step).min(1.0);
            let pred = match &prev {
                Some((lp, up)) => Self::extrapolate(up, &u, (target - lambda) / (lambda - lp)),
                None => self.sweep(u.base + linear_guess * (target - lambda), target),
            };
            if let Some(un) = self.coarse_newton(pred, target) {
                prev = Some((lambda, std::mem::replace(&mut u, un)));
                lambda = target;
                step = (step * 1.5).min(MAX_LOAD_STEP);
            } else {
                step *= 0.5;
                if step < 1e-5 {
                    return Err(ReferenceError::NoConvergence("Kirchhoff load continuation"));
                }
            }
        }
        // Fine grid residual, coarse Jacobian; attainable residual is limited by
        // round-off relative to the size of the unknowns.
        let tol = self.opts.tolerance * u.base.norm().max(1.0);
        let mut best: Option<(f64, Unknowns, Vec<RodState>, f64)> = None;
        for _ in 0..20 {
            let (ends, err) = self.run_all(&u, 1.0, true);
            let r = self
                .assemble(&u, &ends, 1.0)
                .ok_or(ReferenceError::NoConvergence(
                    "Kirchhoff residual not finite",
                ))?;
            let rn = r.norm();
            let done = rn <= tol;
            if best.as_ref().is_none_or(|b| rn < b.0) {
                best = Some((rn, u.clone(), ends, err));
            }
            if done {
                break;
            }
            let (coarse_ends, _) = self.run_all(&u, 1.0, false);
            let dx = self
                .jacobian(&u, &coarse_ends, 1.0)
                .and_then(|j| j.lu().solve(&(-&r)))
                .ok_or(ReferenceError::NoConvergence("singular Kirchhoff Jacobian"))?;
            u = self.retract(&u, &dx);
        }
        let (rn, u, ends, err) =
            best.ok_or(ReferenceError::NoConvergence("Kirchhoff fine solve"))?;
        if rn > 1e3 * tol {
            return Err(ReferenceError::NoConvergence(
                "Kirchhoff fine residual too large",
            ));
        }
        let base = self.start(&u, 0);
        let tip = self.tip(&ends);
        Ok(KirchhoffSolution {
            tip_position: tip.position,
            tip_rotation: tip.rotation.to_rotation_matrix(),
            tip_force: tip.force,
            tip_moment: tip.moment,
            base_force: -base.force,
            base_moment: -base.moment,
            first_moment: tip.first_moment,
            error_estimate: err,
            residual: rn,
        })
    }
}
