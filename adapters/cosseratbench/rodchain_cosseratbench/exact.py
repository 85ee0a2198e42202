"""Exact answers where the suite's reference is a simplification.

The cantilever: the suite scores the tip deflection against linear beam theory,
δ_lin = F L³ / (3 E I). The exact answer of an inextensible, unshearable rod (the
Euler elastica, which rodchain's planar model converges to as 1/n²) differs from it
by about 4e-4 at the suite's load. With θ(s) the angle below the horizontal of a
cantilever clamped level at s = 0 under a dead vertical tip force F:

    EI θ′(s) = F (x(L) − x(s))      (the bending moment of the tip force)
    EI θ″ = −F cos θ,  θ(0) = 0,  θ′(L) = 0,

and its first integral, (EI/2) θ′² = F (sin θ_L − sin θ), gives

    L = √(EI / 2F) ∫₀^θ_L dθ / √(sin θ_L − sin θ),
    δ = √(EI / 2F) ∫₀^θ_L sin θ dθ / √(sin θ_L − sin θ)

(Bisshopp & Drucker 1945, "Large deflection of cantilever beams", Quart. Appl.
Math. 3, eqs. 5–8, in this notation). The first fixes the tip angle θ_L, the second
is the tip deflection. Both integrals have the endpoint singularity (θ_L − θ)^(−1/2),
integrated exactly by QUADPACK's algebraic weight: sin θ_L − sin θ = (θ_L − θ)·g(θ)
with g smooth and g(θ_L) = cos θ_L > 0.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

# The steepest tip angle searched [rad]: toward π/2 the length integral diverges
# (g has a second zero at θ = θ_L = π/2), so loads that turn the tip past it are refused.
_STEEPEST = 1.5


def _g(theta: float, tip: float) -> float:
    """(sin θ_L − sin θ)/(θ_L − θ) = 2 cos((θ_L + θ)/2) sin(d/2)/d, d = θ_L − θ, in the
    product form that has no cancellation; cos θ_L at d = 0."""
    d = tip - theta
    half = np.sinc(d / (2.0 * np.pi))  # sin(d/2)/(d/2)
    return float(np.cos((tip + theta) / 2.0) * half)


def _integral(f, tip: float) -> float:
    value, _ = quad(
        lambda t: f(t) / np.sqrt(_g(t, tip)),
        0.0,
        tip,
        weight="alg",
        wvar=(0.0, -0.5),
        epsabs=0.0,
        epsrel=1e-12,
        limit=200,
    )
    return value


def elastica_tip_deflection(force: float, length: float, stiffness: float) -> float:
    """The Euler elastica's tip deflection δ [m] of a level cantilever of ``length``
    L and bending ``stiffness`` EI under a dead tip ``force`` F > 0 (module docstring)."""
    scale = np.sqrt(stiffness / (2.0 * force))
    if scale * _integral(lambda t: 1.0, _STEEPEST) < length:
        raise ValueError(f"force: turns the tip past {_STEEPEST} rad, beyond this quadrature")

    def length_error(tip: float) -> float:
        return scale * _integral(lambda t: 1.0, tip) - length

    tip = brentq(length_error, 1e-12, _STEEPEST, xtol=1e-15, rtol=1e-15)
    return float(scale * _integral(np.sin, tip))


def heavy_elastica(
    span: float,
    length: float,
    weight: float,
    bending: float,
    stretching: float,
    guess: np.ndarray,
    tolerance: float = 1e-10,
) -> tuple[np.ndarray, float]:
    """The planar heavy elastica pinned at both ends at one height: the exact
    equilibrium of an extensible, unshearable rod (rodchain's `planar-extensible`
    model's continuum limit), with its bending stiffness, which the suite's elastic
    catenary neglects. Returns (points [M, 3] in the x–z plane at unstretched arc
    lengths s = linspace(0, L, M), the horizontal force H).

    Unstretched arc length s, tangent angle θ from +x toward +z, internal force
    n = (H, V) (the part beyond s on the part before it), scalar moment m about
    the plane's normal (a × b = a_x b_z − a_z b_x), weight w per unstretched length:

        n′ = (0, w)                        (force balance: H constant, V′ = w)
        m′ + r′ × n = 0,  m = EI θ′         (moment balance, Euler–Bernoulli)
        r′ = (1 + N/EA)(cos θ, sin θ),  N = H cos θ + V sin θ   (stretch, no shear)

    with x(0) = z(0) = 0, x(L) = span, z(L) = 0 and m(0) = m(L) = 0 (pins): five
    states (x, z, θ, m, V) and the unknown H, six conditions (Antman, "Nonlinear
    Problems of Elasticity", 2nd ed., ch. 4, §4.2: the planar Kirchhoff rod).
    Solved by collocation (scipy's solve_bvp) from ``guess``, points [M, 3] of a
    nearby shape such as the suite's catenary.
    """
    from scipy.integrate import solve_bvp

    s = np.linspace(0.0, length, len(guess))
    slope = np.gradient(guess[:, 2], s), np.gradient(guess[:, 0], s)
    theta = np.arctan2(*slope)
    vertical = weight * (s - length / 2.0)
    horizontal = vertical[-1] / np.tan(theta[-1]) if abs(np.tan(theta[-1])) > 1e-9 else weight

    def rhs(_s, y, p):
        x, _z, th, m, v = y
        (h,) = p
        stretch = 1.0 + (h * np.cos(th) + v * np.sin(th)) / stretching
        return np.vstack(
            [
                stretch * np.cos(th),
                stretch * np.sin(th),
                m / bending,
                -stretch * (np.cos(th) * v - np.sin(th) * h),
                np.full_like(x, weight),
            ]
        )

    def boundary(a, b, _p):
        return np.array([a[0], a[1], a[3], b[0] - span, b[1], b[3]])

    start = np.vstack([guess[:, 0], guess[:, 2], theta, np.zeros_like(s), vertical])
    solution = solve_bvp(rhs, boundary, s, start, p=[horizontal], tol=tolerance, max_nodes=200_000)
    if not solution.success:
        raise RuntimeError(f"heavy elastica: {solution.message}")
    y = solution.sol(s)
    return np.stack([y[0], np.zeros_like(s), y[1]], axis=1), float(solution.p[0])
