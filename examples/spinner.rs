//! Spins the payload of `urdf/spinner.urdf` (0.5 kg on a 0.45 m horizontal steel rod) at 1 rev/s and 20 rad/s with a velocity motor and checks the rod's steady force on it against m ω² r and its weight.
//!
//! `cargo run --release --example spinner`: a smooth 2 s spin-up, held to 6 s, averaged over
//! the last second, at dt = 1/60 and 1/240 with `rodchain simulate`'s 32 substeps × 8
//! sweeps. ω and r are the payload's own (measured); the rod is weightless, so the force on
//! the payload is m ω² r inwards and m g upwards, with no tangential part and no motor torque
//! in steady rotation. Issue 17's targets at 1/60: radial and vertical within 2 %,
//! tangential ≤ 2 % of radial, motor torque ~ 0 (here: its tangential force at the payload,
//! τ/r, ≤ 2 % of radial too). `-- --dt S` (repeatable) runs other time steps instead.

#[path = "scenes/motion.rs"]
mod motion;

use std::f64::consts::TAU;

use motion::{dt_label, spinner, steps_from_args};

fn verdict(ok: bool) -> &'static str {
    if ok {
        "pass"
    } else {
        "FAIL"
    }
}

fn main() {
    println!("| dt (s) | target ω (rad/s) | measured ω (rad/s) | r (m) | m ω² r (N) | radial (N) | radial error | tangential / m ω² r | vertical error | motor torque (N·m) | torque / (m ω² r · r) | radial swing (N) | failed rod steps | µs per step | within 2 % |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for dt in steps_from_args() {
        for target in [TAU, 20.0] {
            let s = match spinner(dt, 32, 8, target, 2.0, 6.0) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("spinner: {e}");
                    std::process::exit(2);
                }
            };
            let ok = s.radial_error().abs() <= 0.02
                && s.vertical_error().abs() <= 0.02
                && s.tangential_error().abs() <= 0.02
                && s.torque_error().abs() <= 0.02;
            println!(
                "| {} | {:.4} | {:.4} | {:.5} | {:.4} | {:.4} | {:.1e} | {:.1e} | {:.1e} | {:.2e} | {:.1e} | {:.2e} | {} | {:.0} | {} |",
                dt_label(s.dt),
                s.target,
                s.omega,
                s.radius,
                s.centripetal,
                s.radial,
                s.radial_error(),
                s.tangential_error(),
                s.vertical_error(),
                s.motor_torque,
                s.torque_error(),
                s.radial_swing,
                s.failed,
                s.micros_per_step,
                verdict(ok),
            );
        }
    }
}
