//! The gripper's cycle in `urdf/cable_on_table.urdf`, shared by `examples/cable_on_table.rs`
//! and `tests/engine/contact/cable.rs`: every 8 s it lifts the cable's end by 0.2 m over the
//! first quarter while dragging it 0.3 m along the cable over the first half, lowers it over
//! the third quarter and drags it back over the second half, each motion a half cosine.

/// The cycle's length \[s\].
pub const CYCLE: f64 = 8.0;

/// The gripper's targets at time t: (drag along x, lift along z) \[m\].
pub fn targets(t: f64) -> (f64, f64) {
    let phase = (t % CYCLE) / CYCLE;
    let half = |u: f64| 0.5 * (1.0 - (std::f64::consts::PI * u.clamp(0.0, 1.0)).cos());
    if phase < 0.5 {
        (0.3 * half(phase * 2.0), 0.2 * half(phase * 4.0))
    } else {
        (
            0.3 * (1.0 - half((phase - 0.5) * 2.0)),
            0.2 * (1.0 - half((phase - 0.5) * 4.0)),
        )
    }
}
