"""The suite's cantilever, solved by `rodchain solve`, against the elastica."""

import numpy as np
import pytest


def _case(n):
    from cosseratbench.experiments.cantilever import build

    from rodchain_cosseratbench.case import map_rod

    scenario = build()
    return scenario, map_rod(scenario, scenario.rods[0], n, "auto", False)


def _exact(scenario):
    from rodchain_cosseratbench.exact import elastica_tip_deflection

    rod = scenario.rods[0]
    force = -rod.loads[0].force[2]
    return elastica_tip_deflection(
        force, rod.length, rod.material.youngs_modulus * rod.second_moment_of_area
    )


def test_case_from_the_scenario(rodchain):
    """The case says what the scenario says: the base at the clamp with B_z along the
    rod, the suite's dead tip force, its material and radius."""
    _, mapped = _case(20)
    case = mapped.case
    assert case["base"]["position"] == [0.0, 0.0, 0.0]
    assert np.allclose(np.asarray(case["base"]["rotation"])[:, 2], [1, 0, 0])
    assert case["tip"] == {"load": {"force": [0.0, 0.0, -7.5e-3], "frame": "world"}}
    assert (
        case["rod"]["youngs_modulus"] == 1e6 and case["rod"]["section"]["circle"]["radius"] == 0.02
    )


def test_tip_converges_to_the_elastica_at_second_order(rodchain):
    """rodchain's chain converges to the Euler elastica as 1/n² (its planar model is
    inextensible and unshearable, as the elastica): at n = 20 (the suite's resolution)
    within 1e-3, and doubling n divides the error by 4 (±15 %: the next term is
    O(1/n⁴), 1/400 of the leading one at n = 20)."""
    from rodchain_cosseratbench.binary import solve

    errors = []
    for n in (20, 40):
        scenario, mapped = _case(n)
        code, result = solve(rodchain, mapped.case)
        assert code == 0, result
        assert result["model"] == "planar"
        errors.append(abs(-result["tip"]["position"][2] - _exact(scenario)) / _exact(scenario))
    assert errors[0] < 1e-3
    assert 4 / 1.15 < errors[0] / errors[1] < 4 * 1.15


def test_the_suite_scores_it(rodchain):
    """Through the suite's registry and its own `run`: completed, at rest, and its
    metric is the linear theory's distance, which the elastica's own 4.1e-4 below
    F L³/3EI and rodchain's 6e-4 below the elastica at n = 20 add up to."""
    from cosseratbench.experiment import COMPLETED, run
    from cosseratbench.registry import load_experiment, load_solver

    solver = load_solver("rodchain")
    result = run(load_experiment("cantilever"), solver)
    assert result.outcome == COMPLETED
    assert result.metrics["settling_residual"] == 0.0
    scenario, _ = _case(20)
    tip = -result.trajectory.positions[0][-1, -1, 2]
    linear = 7.5e-3 / (
        3 * scenario.rods[0].material.youngs_modulus * scenario.rods[0].second_moment_of_area
    )
    assert result.metrics["tip_deflection_error"] == pytest.approx(
        abs(tip - linear) / linear, rel=1e-12
    )
    assert 4e-4 < result.metrics["tip_deflection_error"] < 2e-3
    directors = result.trajectory.directors[0][-1]
    tangents = np.diff(result.trajectory.positions[0][-1], axis=0)
    assert np.allclose(np.linalg.norm(directors, axis=1), 1.0)
    assert np.abs(np.einsum("ij,ij->i", directors, tangents)).max() < 1e-12


def test_dynamics_are_unsupported_with_the_reason(rodchain):
    """The pendulum's result is its motion: reported unsupported, saying why."""
    from cosseratbench.experiment import UNSUPPORTED, run
    from cosseratbench.registry import load_experiment, load_solver

    result = run(load_experiment("pendulum"), load_solver("rodchain"))
    assert result.outcome == UNSUPPORTED
    assert "quasi-static" in result.missing[0]
