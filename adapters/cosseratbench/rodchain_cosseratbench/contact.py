"""A rope with no held end on a fixed cylinder (the capstan experiment) as a rodchain case.

rodchain solves equilibria. A rod held by its contacts alone is a ``free`` base with an
unloaded ``load`` tip among ``obstacles``, laid at the start along the suite's centreline
(``start.shape``: the suite starts from an equilibrium shape, and friction anchors each
contact where the rope lay). What comes back:

- **holds**: the equilibrium (status ``converged``): every frame after the start is it,
  and the suite's "how far the rope moved" is what the equilibrium moved from the laid
  start, the contacts' compliance and the rope's settling, not a creep in time;
- **slides**: no equilibrium exists (status ``no_equilibrium``, exit 6: every contact at
  its friction cone's edge and the sides still unbalanced). A quasi-static solver has no
  answer for how far a sliding rope moves in the suite's 2 s: the run is reported
  unsupported with rodchain's reason, not as a distance.

The mapping: the cylinder (axis along the base frame's y, the rope in its x–z plane) is a
capsule of the cylinder's radius and length, which the rope at its middle sees as the
cylinder; the rope is rodchain's inextensible ``planar`` model (the suite's rope stretches
by up to 1.3 %; laid along the suite's stretched start the chain's heavy side ends about
1 % of its length short of the suite's); n = :data:`SEGMENTS`, not the suite's 100: at
n = 100 the light side's tension T₁ makes T₁δ²/EI ≈ 1 per element, and the contact
iteration from the laid rope does not converge (docs/contact.md, "Held by friction
alone").
"""

from __future__ import annotations

import numpy as np
from cosseratbench.scenario import Cylinder, EndCondition, Rod, Scenario

from rodchain_cosseratbench.case import rod_json

#: The elements rodchain lays the rope with (see the module).
SEGMENTS = 400

#: `rodchain solve`'s exit code for a rod that no equilibrium holds (docs/case-format.md).
NO_EQUILIBRIUM = 6


class Slides(NotImplementedError):
    """No equilibrium holds the rope: it slides (the suite records the run unsupported)."""


def held_by_contact_alone(scenario: Scenario) -> bool:
    """Whether every rod of ``scenario`` has no held end and it has obstacles."""
    return bool(scenario.obstacles) and all(
        rod.start is EndCondition.FREE and rod.end is EndCondition.FREE for rod in scenario.rods
    )


def capsule(obstacle) -> dict:
    """A suite cylinder as the case format's capsule (its flat ends rounded: the rope
    touches it at its middle only)."""
    if not isinstance(obstacle, Cylinder):
        raise NotImplementedError(
            f"a {getattr(obstacle, 'kind', type(obstacle).__name__)} under a rope held by "
            "friction alone is not mapped by this adapter"
        )
    centre, axis = np.asarray(obstacle.center, float), obstacle.unit_axis
    half = axis * obstacle.length / 2
    return {"capsule": {"a": (centre - half).tolist(), "b": (centre + half).tolist(),
                        "radius": obstacle.radius}}


def laid_shape(rod: Rod, cylinder: Cylinder, gravity: np.ndarray, per_metre: int = 4000) -> np.ndarray:
    """The suite's draped start, unstretched, as a fine polyline: the light side hanging
    along gravity up to the cylinder's side, the wrap over the top on the wrap radius
    ρ = R + r (half a turn), and the heavy side hanging along gravity for the rest of the
    rope's rest length. The light side's length is the suite's rest arc length to its
    first point on the wrap (within 1e-3 ρ of the axis). The suite's points are stretched
    as the rope hangs (by up to 1.3 %) and its wrap points bulge out by the sagitta of
    their 2.5 mm chords; rodchain's inextensible chain is laid along the curve it is given,
    its nodes on it, and a start a little off the hanging rope (its sides tilted by the
    suite's 1e-5) is far from balanced for a rope with wL³/EI ≈ 4·10⁴."""
    points = np.asarray(rod.centerline, float)
    rest = rod._arc()  # the suite's unstretched arc length of each point
    centre, axis = np.asarray(cylinder.center, float), cylinder.unit_axis
    rho = cylinder.radius + rod.radius
    offset = points - centre
    radial = offset - np.outer(offset @ axis, axis)
    distance = np.linalg.norm(radial, axis=1)
    on = np.flatnonzero(np.abs(distance - rho) < 1e-3 * rho)
    if len(on) < 2:
        raise NotImplementedError("the rope does not lie on the cylinder at its start")
    down = gravity / np.linalg.norm(gravity)
    side = np.cross(axis, down)
    side /= np.linalg.norm(side)
    if radial[0] @ side < 0:
        side = -side
    middle = centre + axis * (offset[on[0]] @ axis)
    light = rest[on[0]]
    wrapped = np.pi * rho
    heavy = rod.length - light - wrapped
    top = middle + rho * side
    left = top + down * light * np.linspace(1.0, 0.0, max(int(light * per_metre), 2), endpoint=False)[:, None]
    phi = np.linspace(0.0, np.pi, max(int(wrapped * per_metre), 2), endpoint=False)
    arc = middle + rho * (np.outer(np.cos(phi), side) - np.outer(np.sin(phi), down))
    right = middle - rho * side + down * heavy * np.linspace(0.0, 1.0, max(int(heavy * per_metre), 2) + 1)[:, None]
    return np.concatenate([left, arc, right])


def rope_case(scenario: Scenario, rod: Rod) -> dict:
    """The case of ``rod`` held by ``scenario``'s one cylinder alone."""
    if len(scenario.obstacles) != 1:
        raise NotImplementedError("one cylinder under a rope held by friction alone, no more")
    cylinder = scenario.obstacles[0]
    points = np.asarray(rod.centerline, float)
    y = cylinder.unit_axis
    z = points[1] - points[0]
    z = z - (z @ y) * y
    z /= np.linalg.norm(z)
    rotation = np.column_stack([np.cross(y, z), y, z])
    shape = laid_shape(rod, cylinder, np.asarray(scenario.gravity, float))
    return {
        "name": "cosseratbench: held by friction alone",
        "rod": rod_json(rod),
        "segments": SEGMENTS,
        "model": "planar",
        "gravity": list(map(float, scenario.gravity)),
        "base": {"position": shape[0].tolist(), "rotation": rotation.tolist(), "hold": "free"},
        "tip": {"load": {"force": [0.0, 0.0, 0.0], "frame": "world"}},
        "obstacles": [capsule(cylinder)],
        "friction": float(cylinder.friction),
        "start": {"shape": shape.tolist()},
    }


def resampled(shape: np.ndarray, n_elements: int) -> np.ndarray:
    """The centreline ``shape`` at ``n_elements`` + 1 points equally spaced in arc length
    (rodchain's elements are equal)."""
    s = np.linspace(0.0, 1.0, len(shape))
    t = np.linspace(0.0, 1.0, n_elements + 1)
    return np.column_stack([np.interp(t, s, shape[:, k]) for k in range(3)])
