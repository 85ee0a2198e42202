"""The suite's twist rods as cases: the clamp turned by a rotation vector, whole turns kept."""

import numpy as np


def test_twisted_rod_below_greenhill_keeps_its_twist_and_is_stable(rodchain):
    """The suite's first twist rod (tension τ = T L²/B = 1, held at 0.96 of Greenhill's
    critical twist, 13.15 rad, two whole turns and more): the case turns the tip by the
    suite's rotation vector, holds it at L(1 + T/EA), and rodchain returns the straight
    rod carrying the whole twist, ψ(L) = ∫T/GJ ds = 13.15 rad (the torsion moment of a
    straight rod is uniform, so the trapezoid rule is exact up to rounding), judged stable,
    as Greenhill's linearised problem says below its critical twist. It stays straight
    within the suite's imperfection, 1e-4 L (its clamp is the first element of the
    slightly bent start, tilted by ~5e-6 rad)."""
    from cosseratbench.experiments.twist import build

    from rodchain_cosseratbench.binary import solve
    from rodchain_cosseratbench.case import map_rod, section_stiffness
    from rodchain_cosseratbench.solver import _twist

    scenario = build(1.0)
    rod = scenario.rods[0]
    mapped = map_rod(scenario, rod, 50, "auto", False)
    asked = rod.end_motion.rotation[-1][0]
    pose = mapped.case["tip"]["pose"]
    assert pose["rotation_vector"] == [asked, 0.0, 0.0] and asked > 4 * np.pi
    stretch, bending, torsion = section_stiffness(rod)
    tension = bending / rod.length**2
    assert np.isclose(pose["position"][0], rod.length * (1 + tension / stretch), rtol=1e-14)

    code, result = solve(rodchain, mapped.case)
    assert code == 0, result
    twist = _twist(result, torsion)[-1]
    assert abs(twist - asked) < 1e-6 * asked
    assert result["stability"]["verdict"] == "stable"
    shape = np.asarray(result["shape"])
    assert np.abs(shape[:, 1:] - shape[0, 1:]).max() < 1e-4 * rod.length
