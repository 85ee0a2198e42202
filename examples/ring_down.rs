//! Releases the payload of `urdf/ring_down.urdf` (0.3 kg on a 0.4 m aluminium cantilever) from the straight rod and measures its ringing against the massless rod's two-degree-of-freedom closed form.
//!
//! `cargo run --release --example ring_down`: 3 s at dt = 1/60 and 1/240, at rapier's
//! default 4 substeps × 1 sweep and at `rodchain simulate`'s 32 × 8. The frequency comes from the upward
//! crossings of the static sag level over all the full periods; the amplitude kept per
//! period from the peaks above that level (nothing in the scene dissipates: the target is
//! 1). Issue 17's targets: f within 3 % of the reference, ≥ 0.9 of the amplitude per period.
//! `-- --dt S` (repeatable) runs other time steps instead.

#[path = "scenes/motion.rs"]
mod motion;

use motion::{dt_label, ring_down, steps_from_args};

fn verdict(ok: bool) -> &'static str {
    if ok {
        "pass"
    } else {
        "FAIL"
    }
}

fn main() {
    let mut rows = Vec::new();
    for dt in steps_from_args() {
        for (substeps, sweeps) in [(4, 1), (32, 8)] {
            match ring_down(dt, substeps, sweeps, 3.0) {
                Ok(r) => rows.push(r),
                Err(e) => {
                    eprintln!("ring_down: {e}");
                    std::process::exit(2);
                }
            }
        }
    }
    let r0 = &rows[0].reference;
    println!(
        "Reference (massless rod, payload with its rotational inertia): f = {:.4} Hz ({:.4} Hz for a point mass); static sag {:.2} mm, the amplitude released from the straight rod.\n",
        r0.frequency,
        r0.point_mass_frequency,
        r0.sag * 1e3
    );
    println!("| dt (s) | rapier substeps × sweeps (most in a step) | measured f (Hz) | reference f (Hz) | error | periods | amplitude kept per period | first overshoot / sag | last offset / sag | failed rod steps | µs per step | f within 3 % / amplitude ≥ 0.9 |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for r in &rows {
        let error = (r.frequency - r.reference.frequency) / r.reference.frequency;
        let f = if r.frequency.is_finite() {
            format!("{:.4}", r.frequency)
        } else {
            "no oscillation".to_string()
        };
        println!(
            "| {} | {} × {} ({} × {}) | {f} | {:.4} | {:.1e} | {} | {:.4} | {:.3} | {:.3} | {} | {:.0} | {} / {} |",
            dt_label(r.dt),
            r.rapier.0,
            r.rapier.1,
            r.most.0,
            r.most.1,
            r.reference.frequency,
            error,
            r.periods,
            r.amplitude_ratio,
            r.first_peak,
            r.last_offset,
            r.failed,
            r.micros_per_step,
            verdict(error.abs() <= 0.03),
            verdict(r.amplitude_ratio >= 0.9),
        );
    }
}
