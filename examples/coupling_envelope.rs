//! Measures the coupling's stability envelope: a steel rod holding balls of decreasing mass at dt = 1/60, explicit against implicit.

#[path = "../tests/common/stiff_rod.rs"]
mod stiff_rod;

use rodchain::rapier::Coupling;

fn main() {
    println!("| ball mass (kg) | lateral k·dt²/m | axial k·dt²/m | coupling | substeps | bounded | mean error / deflection | rms (m) |");
    println!("|---:|---:|---:|---|---:|---|---:|---:|");
    let rod = stiff_rod::rod();
    for mass in [10.0, 1.0, 0.1, 0.01, 0.001] {
        for (coupling, name) in [
            (Coupling::Explicit, "explicit"),
            (Coupling::Implicit, "implicit"),
        ] {
            for substeps in [1, 4] {
                let o = match stiff_rod::run_rod(rod, mass, 0.01, 0.0, coupling, substeps, 600) {
                    Ok(o) => o,
                    Err(e) => {
                        println!(
                            "| {mass} | | | {name} | {substeps} | refused at insertion: {e} | | |"
                        );
                        continue;
                    }
                };
                let axial = rod.axial_stiffness() / rod.length / 3600.0 / o.mass;
                let (err, rms) = if o.bounded {
                    (
                        format!("{:.1e}", o.mean_error / o.deflection),
                        format!("{:.1e}", o.rms),
                    )
                } else {
                    ("—".into(), "—".into())
                };
                println!(
                    "| {mass} | {:.2} | {axial:.1e} | {name} | {substeps} | {} | {err} | {rms} |",
                    o.lateral_a,
                    if o.bounded { "yes" } else { "no" }
                );
            }
        }
    }
}
