//! The guidewire of issue 19 (`examples/scenes/guidewire.rs`): a 20 cm nitinol-like wire
//! (r = 0.3 mm, E = 50 GPa) pushed by its base into a channel with a 90° bend of capsules.
//! What holds today: the feed of a warm start along the rod's own shape
//! (`ContactState::fed`), and the insertion up to the bend's first contacts, each step
//! balanced and outside the walls. The insertion through the bend does not yet converge
//! (`cargo run --release --example guidewire`; docs/contact.md §7).

#[path = "../../examples/scenes/guidewire.rs"]
#[allow(dead_code)]
mod scene;

use scene::{channel, insert, Walls, BEND_AT, LENGTH, RADIUS, START};

#[test]
fn a_state_fed_along_itself_takes_its_proximal_neighbours_coordinates() {
    // a bent state (the wire pressed into the channel's first contacts) fed by 1 and by ½
    // element: element e takes e − 1's coordinates (and forces), or the mean of e − 1's
    // and the one before's; the first element straight and free
    let n = 50;
    let (steps, outcome) = insert(Walls::Capsules, n, START + 0.5 * LENGTH / n as f64);
    assert!(outcome.is_ok(), "the first steps");
    let x = &steps.last().expect("a step").solution.state;
    let mut bent = x.clone();
    for (j, q) in bent.state.q.iter_mut().enumerate() {
        *q = 1e-3 * (j as f64).sin();
    }
    let dofs = bent.state.q.len() / n;
    assert!(dofs >= 1);
    let one = bent.fed(1.0, n);
    let half = bent.fed(0.5, n);
    for j in 0..bent.state.q.len() {
        let e = j / dofs;
        let want_one = if e == 0 { 0.0 } else { bent.state.q[j - dofs] };
        assert_eq!(one.state.q[j], want_one, "fed by 1: coordinate {j}");
        // the place e − ½ lies halfway between elements e − 1 and e
        let want_half = if e == 0 {
            0.0
        } else {
            0.5 * (bent.state.q[j - dofs] + bent.state.q[j])
        };
        assert!(
            (half.state.q[j] - want_half).abs() < 1e-18,
            "fed by ½: coordinate {j}"
        );
    }
    assert!(one.anchors.is_empty());
    // a state that does not fit is left as it is
    assert_eq!(bent.fed(1.0, n + 1), bent);
}

#[test]
fn the_wire_is_inserted_to_the_bends_first_contacts_outside_the_walls_and_balanced() {
    // the base from z = −0.19 to −0.0875 m (a straight wire's tip would be 12.5 mm past the
    // bend's start): the tip pressed on the bend's outer wall; every step converged, every
    // node outside every wall to 1 % of r, and with no load but the walls' the base
    // balances them: base + Σ f_c = 0
    let n = 50;
    let until = BEND_AT + 0.0125 - LENGTH;
    let (steps, outcome) = insert(Walls::Capsules, n, until);
    if let Err((z, e)) = outcome {
        panic!("at base z = {z}: {e}");
    }
    let walls = channel(Walls::Capsules);
    let mut touched = 0;
    for s in &steps {
        let sol = &s.solution;
        let total = sol.total_contact_wrench();
        let base = sol.solution.base_wrench;
        let scale = sol
            .contacts
            .iter()
            .map(|c| c.force.norm())
            .fold(1e-12, f64::max);
        assert!(
            (base.force + total.force).norm() < 1e-9 * scale,
            "z = {}: {base:?} {total:?}",
            s.base
        );
        for p in &sol.solution.shape {
            for (i, w) in walls.iter().enumerate() {
                let g = w.proximity(&p.coords).distance - RADIUS;
                assert!(
                    g > -0.01 * RADIUS,
                    "z = {}: a node {g:e} m inside wall {i}",
                    s.base
                );
            }
        }
        touched = touched.max(sol.contacts.len());
    }
    assert!(
        touched >= 2,
        "the wire pressed on the walls: {touched} contacts"
    );
}
