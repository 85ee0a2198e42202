//! The ring-down: a payload released on a cantilever, against the massless rod's
//! two-degree-of-freedom closed form (part of `motion`).

use std::f64::consts::TAU;
use std::time::Instant;

use super::{load_scene, G};

/// The massless-rod reference of a rigid payload (mass m, rotational inertia J about its
/// centre of mass, which is the rod's tip) on a cantilever of length L and bending stiffness
/// EI, in the plane of the motion.
///
/// The tip's two degrees of freedom q = (w, θ) (deflection and slope) see the cantilever's
/// tip stiffness, the inverse of its compliance (Euler–Bernoulli; a tip force F and moment
/// M give w = FL³/3EI + ML²/2EI, θ = FL²/2EI + ML/EI):
///
///   K = EI/L³ · [[12, −6L], [−6L, 4L²]],   M = diag(m, J).
///
/// det(K − ω²M) = 0 with a = EI/L³:  mJ ω⁴ − (12aJ + 4aL²m) ω² + 12a²L² = 0, whose lower
/// root is ω² = 2C / (B + √(B² − 4AC)), A = mJ, B = 12aJ + 4aL²m, C = 12a²L² (the stable
/// form of the quadratic's small root). J → 0 gives the point mass's ω² = 3a/m; a small J
/// lowers it by the factor (1 + 3J/(mL²))^(−½) to first order.
#[derive(Clone, Copy, Debug)]
pub struct RingReference {
    /// f \[Hz\] of the payload with its rotational inertia.
    pub frequency: f64,
    /// f \[Hz\] of a point mass m (J = 0): √(3EI/(mL³))/2π.
    pub point_mass_frequency: f64,
    /// The static sag under the payload's weight, mgL³/3EI \[m\]: the oscillation's centre
    /// and, released from the straight rod, its amplitude.
    pub sag: f64,
}

impl RingReference {
    /// The reference for a payload of `mass` and `inertia` on a rod of `length` and `ei`.
    pub fn new(mass: f64, inertia: f64, length: f64, ei: f64) -> Self {
        let a = ei / length.powi(3);
        let (qa, qb, qc) = (
            mass * inertia,
            12.0 * a * inertia + 4.0 * a * length * length * mass,
            12.0 * a * a * length * length,
        );
        let omega2 = 2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt());
        Self {
            frequency: omega2.sqrt() / TAU,
            point_mass_frequency: (3.0 * a / mass).sqrt() / TAU,
            sag: mass * G * length.powi(3) / (3.0 * ei),
        }
    }
}

/// What a ring-down run measured.
#[derive(Clone, Debug)]
pub struct RingDown {
    /// The time step \[s\].
    pub dt: f64,
    /// rapier's substeps × sweeps, and the most `Rods::step` took (substeps of the world
    /// step × sweeps).
    pub rapier: (usize, usize),
    /// The most (world substeps, sweeps) a step took.
    pub most: (usize, usize),
    /// The reference.
    pub reference: RingReference,
    /// The measured frequency \[Hz\] (NaN without two upward crossings of the sag level).
    pub frequency: f64,
    /// Full periods measured.
    pub periods: usize,
    /// The amplitude kept per period, the geometric mean of successive peak ratios
    /// (NaN without two periods).
    pub amplitude_ratio: f64,
    /// The first swing below the sag level in the first period over the reference sag: 1
    /// for the undamped ring (down to twice the sag), 0 when the payload settles onto the
    /// sag without overshooting it.
    pub first_peak: f64,
    /// The tip's last distance from the sag level over the reference sag.
    pub last_offset: f64,
    /// Rod solves that failed.
    pub failed: usize,
    /// Wall time per `Rods::step` \[µs\].
    pub micros_per_step: f64,
}

/// Upward crossings of `level` by the samples (t, x), linearly interpolated.
fn upward_crossings(samples: &[(f64, f64)], level: f64) -> Vec<f64> {
    samples
        .windows(2)
        .filter_map(|w| {
            let ((t0, x0), (t1, x1)) = (w[0], w[1]);
            (x0 < level && x1 >= level).then(|| t0 + (t1 - t0) * (level - x0) / (x1 - x0))
        })
        .collect()
}

/// A ringing signal's frequency and decay, measured without fitting a model.
#[derive(Clone, Copy, Debug)]
pub struct Ring {
    /// Full periods between the first and the last upward crossing of the level.
    pub periods: usize,
    /// periods / (time from the first to the last upward crossing) \[Hz\] (NaN without two
    /// crossings).
    pub frequency: f64,
    /// (A_last / A_first)^(1/(periods − 1)), A the highest point above the level in each full
    /// period: the geometric mean of the amplitude kept per period (NaN without two periods).
    pub amplitude_ratio: f64,
    /// The deepest point below the level within the first `period_guess`.
    pub first_overshoot: f64,
}

impl Ring {
    /// Measures samples (t, x) about `level`; `period_guess` bounds the first overshoot's
    /// window.
    pub fn measure(samples: &[(f64, f64)], level: f64, period_guess: f64) -> Self {
        let ups = upward_crossings(samples, level);
        let periods = ups.len().saturating_sub(1);
        let frequency = if periods > 0 {
            periods as f64 / (ups[periods] - ups[0])
        } else {
            f64::NAN
        };
        let peaks: Vec<f64> = ups
            .windows(2)
            .map(|c| {
                samples
                    .iter()
                    .filter(|(t, _)| *t >= c[0] && *t <= c[1])
                    .map(|(_, x)| x - level)
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let amplitude_ratio = match (peaks.first(), peaks.last()) {
            (Some(a), Some(b)) if peaks.len() > 1 && *a > 0.0 => {
                (b / a).max(0.0).powf(1.0 / (peaks.len() - 1) as f64)
            }
            _ => f64::NAN,
        };
        let t0 = samples.first().map_or(0.0, |s| s.0);
        let first_overshoot = samples
            .iter()
            .filter(|(t, _)| *t <= t0 + period_guess)
            .map(|(_, x)| level - x)
            .fold(0.0, f64::max);
        Self {
            periods,
            frequency,
            amplitude_ratio,
            first_overshoot,
        }
    }
}

/// Releases `urdf/ring_down.urdf`'s payload from the straight rod and follows the tip for
/// `seconds`: the frequency from the upward crossings of the sag level (full periods between
/// the first and the last), the amplitude per period from the peaks above the level between
/// successive crossings.
pub fn ring_down(
    dt: f64,
    substeps: usize,
    sweeps: usize,
    seconds: f64,
) -> Result<RingDown, String> {
    let (mut w, mut rods, scene) = load_scene("ring_down.urdf", dt, substeps, sweeps)?;
    let link = rods.by_name("beam").ok_or("no rod `beam`")?;
    let rod = link.desc.rod;
    let payload = scene.links["payload"];
    let body = &w.bodies[payload];
    // the rod is weightless, so nothing of it is lumped into the payload (with weight its half
    // would be, and rapier's mass and inertia, which the motion carries, would include it)
    let (mass, inertia) = (
        f64::from(body.mass()),
        f64::from(body.mass_properties().local_mprops.principal_inertia().y),
    );
    let reference = RingReference::new(mass, inertia, rod.length, rod.bending_stiffness_y());
    let z0 = f64::from(body.translation().z);
    let mut samples = Vec::new();
    let (mut failed, mut most, mut wall) = (0, (0, 0), 0.0);
    let steps = (seconds / dt).round() as usize;
    for step in 1..=steps {
        let start = Instant::now();
        let r = rods.step(&mut w);
        wall += start.elapsed().as_secs_f64();
        failed += r.failed;
        most = most.max((r.substeps, r.sweeps));
        let z = f64::from(w.bodies[payload].translation().z) - z0;
        samples.push((step as f64 * dt, z));
    }
    let level = -reference.sag;
    let ring = Ring::measure(&samples, level, 1.0 / reference.frequency);
    let last_offset = samples
        .last()
        .map_or(f64::NAN, |(_, z)| (z - level) / reference.sag);
    Ok(RingDown {
        dt,
        rapier: (substeps, sweeps),
        most,
        reference,
        frequency: ring.frequency,
        periods: ring.periods,
        amplitude_ratio: ring.amplitude_ratio,
        first_peak: ring.first_overshoot / reference.sag,
        last_offset,
        failed,
        micros_per_step: wall / steps as f64 * 1e6,
    })
}
