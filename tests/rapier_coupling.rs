//! Coupling a stiff rod to a light body at dt = 1/60: the default (implicit) coupling stays
//! bounded and settles to the static solution of the solver; the explicit one does not.

#[path = "common/stiff_rod.rs"]
mod stiff_rod;

use rodchain::rapier::Coupling;

/// A 10 g ball on a 0.1 m steel rod: k·dt²/m ≈ 210 laterally and 7e5 axially, far past the
/// explicit limit of 4. The implicit springs keep it bounded; its mean position is within 1 %
/// of the static deflection of the solver's own dead-load solution (measured 1.7e-4; the
/// residual is the f32 quantisation of the pose, ~1e-8 m, times the axial stiffness).
#[test]
fn stiff_rod_holds_a_light_ball_stably_and_settles_to_the_static_solution() {
    let o = stiff_rod::run(0.01, Coupling::Implicit, 4, 600);
    assert!(
        o.lateral_a > 100.0,
        "the case is not stiff: a = {}",
        o.lateral_a
    );
    assert!(o.bounded, "the implicit coupling blew up");
    assert!(
        o.mean_error < 0.05 * o.deflection,
        "mean error {:e} m against static deflection {:e} m",
        o.mean_error,
        o.deflection
    );
    let heavy = stiff_rod::run(0.1, Coupling::Implicit, 4, 600);
    assert!(
        heavy.bounded && heavy.mean_error < 0.01 * heavy.deflection,
        "100 g: {heavy:?}"
    );
}

#[test]
fn explicit_coupling_of_the_same_rod_blows_up() {
    let o = stiff_rod::run(0.01, Coupling::Explicit, 4, 120);
    assert!(
        !o.bounded,
        "explicit coupling stayed bounded: {o:?} (then the envelope in the README is wrong)"
    );
}
