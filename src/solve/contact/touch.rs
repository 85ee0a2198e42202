//! Where a contact is first made along the cold path's load continuation \[contact.md §2a\]:
//! a frictional contact is anchored at its material point where it first touched, not where
//! that point was at the start of the continuation step that made it.
//!
//! Each continuation step is anchored at its start, the previous step's equilibrium. A
//! contact that appears during a step would count its tangential approach from that start
//! as slip (a tip pushed into a wall would slip to the cone's edge at once). So a step that
//! makes a new contact (a force on an obstacle where the start had none, in the same or a
//! neighbouring element, and no candidate within [`touching_gap`]) is not taken: the load
//! fraction at first touch λ* is bracketed between the start (no contact, gap g > 0) and
//! the step's end (contact), by regula falsi on the start states' gaps g(λ) (smooth while
//! the rod is free of that obstacle) kept strictly below the root, until a state without
//! the contact lies within `touching_gap` of it. The step taken from there anchors the new
//! contact within that gap's approach of where it touched.

use super::eval::{ContactEval, ContactState};

/// The gap below which a candidate counts as touching \[m\]: 10⁻⁸ L. A contact anchored
/// from a state this close counts at most its tangential approach over this last gap as
/// slip (10⁻⁸ L times the ratio of the point's tangential to normal speed).
pub(crate) fn touching_gap(length: f64) -> f64 {
    1e-8 * length
}

/// A first touch bracketed in the load fraction.
pub(crate) struct Bracket {
    /// The load fraction known to make the contact (from the current start).
    pub(crate) hi: f64,
    /// The (element, obstacle) cells where it is made ([`new_contacts`]).
    pub(crate) cells: Vec<usize>,
    /// The gap there at the current start ([`gap_near`]).
    pub(crate) gap: Option<f64>,
    /// (λ, gap) at the start before, for regula falsi.
    pub(crate) before: Option<(f64, f64)>,
    /// The tries left.
    pub(crate) tries: usize,
}

/// The (element, obstacle) cells of a state: `true` where a candidate carries a normal
/// force, or comes within `touching` of its obstacle, in that element or a neighbour.
pub(crate) fn touched_cells(
    ce: &ContactEval,
    m: usize,
    elements: usize,
    touching: f64,
) -> Vec<bool> {
    let mut own = vec![false; elements * m];
    // (the obstacle slots only: the rod against itself is frictionless)
    for (k, lam) in ce
        .state
        .normal_forces
        .iter()
        .enumerate()
        .take(2 * elements * m)
    {
        if *lam > 0.0 {
            own[(k / (2 * m)) * m + k % m] = true;
        }
    }
    for p in ce
        .pairs
        .iter()
        .filter(|p| p.kept && p.gap <= touching && p.obstacle < m)
    {
        own[(p.slot / (2 * m)) * m + p.slot % m] = true;
    }
    let mut out = vec![false; elements * m];
    for e in 0..elements {
        for o in 0..m {
            out[e * m + o] =
                (e.saturating_sub(1)..=(e + 1).min(elements - 1)).any(|f| own[f * m + o]);
        }
    }
    out
}

/// The cells where `reached` carries a normal force that `start` (its [`touched_cells`])
/// did not have near it: the contacts made during the step.
pub(crate) fn new_contacts(start: &[bool], reached: &ContactState, m: usize) -> Vec<usize> {
    let mut out: Vec<usize> = reached
        .normal_forces
        .iter()
        .enumerate()
        .take(2 * start.len())
        .filter(|(_, lam)| **lam > 0.0)
        .map(|(k, _)| (k / (2 * m)) * m + k % m)
        .filter(|&cell| !start[cell])
        .collect();
    out.dedup();
    out
}

/// The smallest gap at `ce` of the candidates in `cells` and their neighbours (`None` when
/// every element there is clear of its obstacle, so no candidate was formed).
pub(crate) fn gap_near(ce: &ContactEval, cells: &[usize], m: usize) -> Option<f64> {
    ce.pairs
        .iter()
        .filter(|p| p.kept && p.obstacle < m)
        .filter(|p| {
            let (e, o) = (p.slot / (2 * m), p.slot % m);
            cells
                .iter()
                .any(|&c| c % m == o && (c / m).abs_diff(e) <= 1)
        })
        .map(|p| p.gap)
        .min_by(f64::total_cmp)
}

/// The next load fraction to try inside the bracket (`lo`, `hi`) of the first touch: regula
/// falsi on the two last contact-free states' gaps (λ, g), aimed 90 % of the way from `lo`
/// to the root so that it lands short of it, else the bracket's midpoint.
pub(crate) fn next_target(lo: (f64, Option<f64>), before: Option<(f64, f64)>, hi: f64) -> f64 {
    let mid = 0.5 * (lo.0 + hi);
    let (Some(g_lo), Some((l_b, g_b))) = (lo.1, before) else {
        return mid;
    };
    let slope = (g_lo - g_b) / (lo.0 - l_b);
    if !(slope < 0.0 && slope.is_finite()) {
        return mid;
    }
    let root = lo.0 - g_lo / slope;
    let aim = lo.0 + 0.9 * (root - lo.0);
    if aim > lo.0 && aim < hi {
        aim
    } else {
        mid
    }
}

#[cfg(test)]
mod tests {
    use super::next_target;

    #[test]
    fn regula_falsi_lands_short_of_a_linear_gaps_root() {
        // g(λ) = 0.5 − λ: root at 0.5; from (0.2, 0.3) and (0.0, 0.5), 90 % of the way
        let t = next_target((0.2, Some(0.3)), Some((0.0, 0.5)), 1.0);
        assert!((t - (0.2 + 0.9 * 0.3)).abs() < 1e-15, "{t}");
        // without a second point, or a gap that opens, bisection
        assert_eq!(next_target((0.2, Some(0.3)), None, 1.0), 0.6);
        assert_eq!(next_target((0.2, Some(0.3)), Some((0.0, 0.1)), 1.0), 0.6);
    }
}
