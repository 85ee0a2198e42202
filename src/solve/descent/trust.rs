//! The trust-region subproblem on the block-tridiagonal Hessian (`docs/solver.md` §4.2):
//! min m(s) = gᵀs + ½ sᵀHs subject to ‖s‖_M ≤ Δ, in the elastic metric ‖s‖²_M = sᵀMs.
//!
//! The solution is s(μ) = −(H + μM)⁻¹g with μ ≥ 0, H + μM positive semidefinite and
//! μ(‖s‖_M − Δ) = 0 (Moré & Sorensen 1983, REFERENCES.md MS83). μ = 0 when the Newton step is inside the
//! region and H positive definite; otherwise μ solves 1/‖s(μ)‖_M = 1/Δ by Newton's method,
//! d‖s‖²_M/dμ = −2 (Ms)ᵀ(H + μM)⁻¹(Ms), each trial one O(N) factorisation (whose inertia
//! says whether H + μM is positive definite). When g has no component along a direction of
//! negative curvature (a saddle of symmetric loading: the straight column), s(μ) stays
//! inside the region as μ falls to its floor and the step is completed along the lowest
//! eigenvector v of (H, M) to the boundary — the "hard case" — so the iteration leaves the
//! saddle instead of settling on it.

use nalgebra::DVector;

use super::super::block_tridiagonal::BlockTridiagonal;
use super::curvature::Curvature;

/// A trust-region step.
pub(crate) struct Step {
    /// s, in body coordinates.
    pub(crate) s: DVector<f64>,
    /// m(s) = gᵀs + ½ sᵀHs, the predicted change of the energy (≤ 0).
    pub(crate) predicted: f64,
    /// ‖s‖_M.
    pub(crate) norm: f64,
}

/// Buffers and the last multiplier, reused between iterations.
pub(crate) struct TrustRegion<const D: usize> {
    work: DVector<f64>,
    hs: DVector<f64>,
    ms: DVector<f64>,
    trial: DVector<f64>,
    /// The last μ > 0 that made H + μM positive definite (a start for the next search).
    mu_hint: f64,
}

impl<const D: usize> TrustRegion<D> {
    pub(crate) fn new(size: usize) -> Self {
        Self {
            work: DVector::zeros(size),
            hs: DVector::zeros(size),
            ms: DVector::zeros(size),
            trial: DVector::zeros(size),
            mu_hint: 1.0,
        }
    }

    /// ‖v‖_M.
    fn norm(&mut self, h: &Curvature<D>, m: &BlockTridiagonal<D>, v: &DVector<f64>) -> f64 {
        h.apply_metric(m, v, &mut self.work);
        v.dot(&self.work).max(0.0).sqrt()
    }

    /// s(μ) = −(H + μM)⁻¹g into `s` if H + μM is positive definite.
    fn try_mu(
        &mut self,
        h: &mut Curvature<D>,
        m: &BlockTridiagonal<D>,
        g: &DVector<f64>,
        mu: f64,
        s: &mut DVector<f64>,
    ) -> bool {
        if !h.factor(mu, m) {
            return false;
        }
        s.copy_from(g);
        s.neg_mut();
        h.solve_in_place(s);
        s.iter().all(|v| v.is_finite())
    }

    /// Solves the subproblem for radius Δ into `s`. `None` when no positive definite
    /// H + μM was found (the matrices are not finite).
    pub(crate) fn solve(
        &mut self,
        h: &mut Curvature<D>,
        m: &BlockTridiagonal<D>,
        g: &DVector<f64>,
        radius: f64,
        mut s: DVector<f64>,
    ) -> Option<Step> {
        // 1. the Newton step, if H is positive definite and it fits
        let mut mu_floor = 0.0; // H + μM is indefinite at and below this μ
        let mut mu;
        let indefinite = !self.try_mu(h, m, g, 0.0, &mut s);
        if !indefinite {
            let n = self.norm(h, m, &s);
            if n <= radius {
                return Some(self.finish(h, g, s, n));
            }
            mu = 0.0;
        } else {
            mu = self.mu_hint.max(1e-8);
            // 2. raise μ until H + μM is positive definite
            let mut tries = 0;
            while !self.try_mu(h, m, g, mu, &mut s) {
                mu_floor = mu;
                mu *= 4.0;
                tries += 1;
                if tries > 60 {
                    return None;
                }
            }
        }
        // 3. Newton's method on 1/‖s(μ)‖ = 1/Δ, μ kept above the floor; the factor is
        //    always that of H + μM for the current μ
        let mut n = self.norm(h, m, &s);
        let mut ms = std::mem::replace(&mut self.ms, DVector::zeros(0));
        let mut trial = std::mem::replace(&mut self.trial, DVector::zeros(0));
        for _ in 0..12 {
            if (n - radius).abs() <= 0.1 * radius || (mu_floor > 0.0 && mu - mu_floor <= 1e-6 * mu)
            {
                break;
            }
            h.apply_metric(m, &s, &mut ms);
            let q = h.inverse_quadratic_form(&ms);
            let mut next = mu + (n / radius - 1.0) * (n * n / q.max(f64::MIN_POSITIVE));
            if next <= mu_floor {
                next = 0.5 * (mu + mu_floor);
            }
            if (next - mu).abs() <= 1e-12 * mu.max(f64::MIN_POSITIVE) {
                break;
            }
            if self.try_mu(h, m, g, next, &mut trial) {
                mu = next;
                std::mem::swap(&mut s, &mut trial);
                n = self.norm(h, m, &s);
            } else {
                mu_floor = next;
                let restored = self.try_mu(h, m, g, mu, &mut trial);
                debug_assert!(restored, "H + μM was positive definite at this μ");
            }
        }
        if mu > 0.0 {
            self.mu_hint = mu;
        }
        self.ms = ms;
        self.trial = trial;
        // 4. the hard case: inside the region with μ at its floor (H indefinite); the
        //    completion along v lowers the model only there ((H + μM)v ≈ 0)
        if indefinite && n < 0.9 * radius {
            // two candidates for v: from the step itself (the eigenvector the gradient leans
            // towards, which picks a branch when the lowest eigenvalue is degenerate) and,
            // near a stationary point only (the step within a tenth of the radius), from a
            // smooth start, which finds a negative curvature the gradient has no part in, as
            // at a symmetric saddle. Away from one the symmetry of the state is kept: the
            // iteration leaves a saddle only when it would otherwise settle on it.
            let mut best: Option<(f64, DVector<f64>)> = None;
            let seeds: &[Option<&DVector<f64>>] = if n < 0.1 * radius {
                &[Some(&s), None]
            } else {
                &[Some(&s)]
            };
            for &seed in seeds {
                let v = self.lowest_direction(h, m, seed);
                if let Some((value, step)) = self.complete(h, m, g, &s, &v, radius) {
                    if best.as_ref().is_none_or(|(b, _)| value < *b) {
                        best = Some((value, step));
                    }
                }
            }
            if let Some((_, step)) = best {
                s = step;
                n = self.norm(h, m, &s);
            }
        }
        Some(self.finish(h, g, s, n))
    }

    /// The eigenvector of the pencil (H, M) for its lowest eigenvalue, by inverse iteration
    /// with the current factor of H + μM (μ above −λ_min, so that eigenvalue is the one
    /// nearest zero): v ← (H + μM)⁻¹ M v, twenty steps from `seed` or a smooth vector.
    /// Seeded with the step, a degenerate lowest eigenspace (the two bending planes of a
    /// round column) yields the eigenvector the gradient leans towards, so an imperfection
    /// picks the branch however small it is.
    fn lowest_direction(
        &mut self,
        h: &Curvature<D>,
        m: &BlockTridiagonal<D>,
        seed: Option<&DVector<f64>>,
    ) -> DVector<f64> {
        let smooth =
            || DVector::from_fn(self.hs.len(), |i, _| 1.0 + 0.3 * ((i as f64) * 0.61).sin());
        let mut v = match seed {
            Some(s) if s.norm() > 0.0 => s.clone(),
            _ => smooth(),
        };
        for _ in 0..20 {
            h.apply_metric(m, &v, &mut self.work);
            v.copy_from(&self.work);
            h.solve_in_place(&mut v);
            let norm = v.norm();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            v /= norm;
        }
        v
    }

    /// s + τv on the boundary ‖s + τv‖_M = Δ (τ² vᵀMv + 2τ sᵀMv + ‖s‖²_M − Δ² = 0), the root
    /// of lower model, and the model's change m(s + τv) − m(s) = τ(g + Hs)ᵀv + ½τ²vᵀHv;
    /// `None` unless v has negative curvature.
    fn complete(
        &mut self,
        h: &Curvature<D>,
        m: &BlockTridiagonal<D>,
        g: &DVector<f64>,
        s: &DVector<f64>,
        v: &DVector<f64>,
        radius: f64,
    ) -> Option<(f64, DVector<f64>)> {
        h.apply(v, &mut self.hs);
        let curvature = v.dot(&self.hs);
        if curvature.is_nan() || curvature >= 0.0 {
            return None;
        }
        h.apply_metric(m, v, &mut self.work);
        let (vv, sv) = (v.dot(&self.work), s.dot(&self.work));
        h.apply_metric(m, s, &mut self.work);
        let ss = s.dot(&self.work);
        let disc = (sv * sv - vv * (ss - radius * radius)).max(0.0).sqrt();
        h.apply(s, &mut self.work);
        let slope = g.dot(v) + self.work.dot(v);
        let model = |t: f64| t * slope + 0.5 * t * t * curvature;
        let (t1, t2) = ((-sv + disc) / vv, (-sv - disc) / vv);
        let tau = if model(t1) <= model(t2) { t1 } else { t2 };
        Some((model(tau), s + v * tau))
    }

    fn finish(&mut self, h: &Curvature<D>, g: &DVector<f64>, s: DVector<f64>, norm: f64) -> Step {
        h.apply(&s, &mut self.hs);
        let predicted = g.dot(&s) + 0.5 * s.dot(&self.hs);
        Step { s, predicted, norm }
    }
}
