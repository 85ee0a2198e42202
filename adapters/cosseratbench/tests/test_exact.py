"""The exact answers against another method each."""

import numpy as np
import pytest

scipy = pytest.importorskip("scipy")
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from rodchain_cosseratbench.exact import elastica_tip_deflection, heavy_elastica


@pytest.mark.parametrize("load", [0.06, 1.0, 3.0])  # F L²/EI: the suite's, and large
def test_elastica_quadrature_matches_shooting(load):
    """The quadrature (Bisshopp & Drucker) against shooting on EI θ″ = −F cos θ,
    θ(0) = 0, θ′(L) = 0, integrated at rtol 1e-12: they agree to ~1e-10 relative."""
    force, length, stiffness = load, 1.0, 1.0

    def rhs(_s, y):
        _x, _z, theta, rate = y
        return [np.cos(theta), np.sin(theta), rate, -force / stiffness * np.cos(theta)]

    def shoot(rate):
        return solve_ivp(rhs, (0, length), [0, 0, 0, rate], rtol=1e-12, atol=1e-14)

    rate = brentq(lambda k: shoot(k).y[3, -1], 0.0, 10.0 * load, xtol=1e-15)
    shot = shoot(rate).y[1, -1]
    assert elastica_tip_deflection(force, length, stiffness) == pytest.approx(shot, rel=1e-9)


def test_elastica_tends_to_linear_theory():
    """At F L²/EI = 1e-3 the elastica's correction to F L³/3EI is O((F L²/EI)²) ≈ 1e-7."""
    force = 1e-3
    assert elastica_tip_deflection(force, 1.0, 1.0) == pytest.approx(force / 3.0, rel=1e-6)


def test_heavy_elastica_tends_to_the_elastic_catenary():
    """With EI → 0 the heavy elastica becomes the suite's elastic catenary (its own
    closed form, sinh/cosh, shares nothing with the collocation here). Bending acts in
    boundary layers λ = √(EI/H) at the pins, where the moment-free pin unbends the
    catenary's curvature κ₀ ≲ 1/L; the shape moves by about κ₀λ² ≤ EI/(H L). At 1 %
    of the suite's EI that is 2e-5 L, and the shapes must agree within it (measured:
    7e-6 L; at the full EI they differ by 3.9e-4 L, twenty times more)."""
    catenary = pytest.importorskip("cosseratbench.experiments.catenary")
    scenario = catenary.build(1e6, 0.8)
    rod = scenario.rods[0]
    weight = rod.material.density * rod.area * 9.81
    reference = catenary.reference_curve(rod, 9.81, 0.8)
    bending = 1e-2 * rod.material.youngs_modulus * rod.second_moment_of_area
    curve, horizontal = heavy_elastica(
        0.8, rod.length, weight, bending, rod.material.youngs_modulus * rod.area, reference
    )
    assert np.abs(curve - reference).max() < bending / (horizontal * rod.length)
