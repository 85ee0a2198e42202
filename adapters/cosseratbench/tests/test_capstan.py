"""The suite's capstan ropes as rodchain cases: held by friction alone, or no equilibrium."""

import numpy as np


def _case(overhang, friction):
    from cosseratbench.experiments.capstan import build

    from rodchain_cosseratbench.contact import rope_case

    scenario = build(overhang, friction)
    return scenario, rope_case(scenario, scenario.rods[0])


def test_rope_below_its_holding_overhang_holds_by_its_contacts_alone(rodchain):
    """The suite's rope at μ = 0.1 with its heavy side at 0.9 of the suite's holding
    overhang h₂* (the heavy-rope capstan): rodchain finds the equilibrium with the base
    free, every contact inside its cone, and the contacts carrying the whole weight
    (Σ f + W = 0 to 1e-6 W). Not asserted, and open: that it holds where it lay (the
    equilibrium found has the rope slid some 6 cm towards its light side, to the far
    limit; docs/contact.md §9, Limits)."""
    from rodchain_cosseratbench.binary import solve

    scenario, case = _case(0.9, 0.1)
    code, result = solve(rodchain, case, timeout=600)
    assert code == 0, result.get("message")
    rod = scenario.rods[0]
    weight = rod.material.density * rod.area * 9.81 * rod.length
    assert np.linalg.norm(result["base_wrench"]["force"]) < 1e-6 * weight
    total = np.zeros(3)
    for c in result["contacts"]:
        f, n = np.asarray(c["force"]), np.asarray(c["normal"])
        normal = f @ n
        assert np.linalg.norm(f - normal * n) <= 0.1 * normal * (1 + 1e-9) + 1e-15
        total += f
    assert abs(total[2] - weight) < 1e-6 * weight


def test_rope_past_its_holding_overhang_has_no_equilibrium(rodchain):
    """At 1.1 h₂* (μ = 0.1) no equilibrium holds the rope: exit 6, status
    `no_equilibrium`, the message saying it slides, and no shape in the output."""
    from rodchain_cosseratbench.binary import solve
    from rodchain_cosseratbench.contact import NO_EQUILIBRIUM

    _, case = _case(1.1, 0.1)
    code, result = solve(rodchain, case, timeout=600)
    assert code == NO_EQUILIBRIUM and result["status"] == "no_equilibrium", result
    assert "slides" in result["message"] and "shape" not in result
