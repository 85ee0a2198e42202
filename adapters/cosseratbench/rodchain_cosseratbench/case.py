"""One cosseratbench rod as one rodchain case (the JSON case format).

What maps, and how:

- rodchain's rod is straight and stress-free along its base frame's z axis, from the
  base point. The base is the suite's start end (or its end, when only the end is
  held, with the rod read backwards); B_z is the first element's tangent.
- B_x is chosen so that rodchain's planar model (bending in B's x–z plane) applies
  when the problem is planar: along the part of gravity, else of the tip load,
  perpendicular to B_z; else the suite's ``normal``. The section is round, so the
  choice changes nothing physical; the suite's director d1 is carried as the fixed
  vector of B coordinates it is at t = 0 (see ``solver.directors``).
- A clamped end's final pose: the suite's motion, at its last time, turns the end by
  the rotation vector r about its start (R = exp(r̂)·R₀). rodchain's
  ``tip.pose.rotation_vector`` φ turns the tip from the base's axes, R_tip =
  exp(φ̂)·R_base, and keeps whole turns; with a fixed base (the suite's only case)
  φ = r.
- A clamped end that slides along an axis under a dead load (the twist experiment)
  cannot be stated in the case format on main. It is held where the straight rod
  under that load puts it, at L(1 + T/EA) along the axis. For the straight state
  this is exact, and its stability (the second variation) is the same as the
  sliding clamp's: the end shortening is second order in the sideways
  displacement w, and the dead load's work on it, T∫w′²/2, is the pre-tension's
  term of the held rod's second variation. Past buckling the two differ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from cosseratbench.scenario import End, EndCondition, Rod, Scenario

_SMALL = 1e-12


@dataclass(frozen=True)
class Mapped:
    """One rod as a case, and what is needed to read its answer back."""

    case: dict
    reversed: bool  # the suite's end is rodchain's base
    base_rotation: np.ndarray  # R_B, columns B's axes in W
    d1_in_base: np.ndarray  # the suite's director d1 at the base, in B coordinates
    base_pinned: bool  # the suite's base end is pinned (not clamped)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def frame(tangent: np.ndarray, across: np.ndarray) -> np.ndarray:
    """The rotation whose z column is ``tangent`` and x column ``across`` made
    perpendicular to it (Gram–Schmidt); y = z × x, so det = +1."""
    z = unit(tangent)
    x = across - (across @ z) * z
    x = unit(x)
    return np.column_stack([x, np.cross(z, x), z])


def _held(condition: EndCondition) -> bool:
    return condition is not EndCondition.FREE


def _load_at(rod: Rod, end: End) -> np.ndarray:
    return sum((np.asarray(p.force, float) for p in rod.loads if p.at is end), np.zeros(3))


def rod_json(rod: Rod) -> dict:
    """The case's `rod` object for the suite's rod: a solid circle of its radius and material."""
    m = rod.material
    return {
        "length": rod.length,
        "section": {"circle": {"radius": rod.radius}},
        "youngs_modulus": m.youngs_modulus,
        "shear_modulus": m.shear_modulus,
        "density": m.density,
    }


def section_stiffness(rod: Rod) -> tuple[float, float, float]:
    """EA, EI, GJ of the suite's round rod (J = 2I for a circle)."""
    m = rod.material
    return (
        m.youngs_modulus * rod.area,
        m.youngs_modulus * rod.second_moment_of_area,
        m.shear_modulus * 2.0 * rod.second_moment_of_area,
    )


def map_rod(scenario: Scenario, rod: Rod, n_elements: int, model: str, pinned_base: bool) -> Mapped:
    """The case for ``rod`` at ``n_elements`` elements. ``pinned_base`` says whether
    rodchain accepts ``base.hold = "pin"``; without it a pinned base is written as a
    clamp along the first element, for the caller's search (``solver``).

    Raises ``NotImplementedError`` (the suite's "unsupported") for what the case
    format cannot say."""
    start, end = rod.start, rod.end
    if not _held(start) and not _held(end):
        raise NotImplementedError(
            "a rod with no held end (held by contact and friction alone) cannot be "
            "expressed in rodchain's case format yet"
        )
    reversed_ = not _held(start)
    base_end, tip_end = (End.END, End.START) if reversed_ else (End.START, End.END)
    points = np.asarray(rod.centerline, float)
    if reversed_:
        points = points[::-1]
    if rod.motion(base_end) is not None:
        raise NotImplementedError("a driven base is not mapped by this adapter")

    tangent = unit(points[1] - points[0])
    gravity = np.asarray(scenario.gravity, float)
    tip_load = _load_at(rod, tip_end) if not _held(rod.condition(tip_end)) else np.zeros(3)
    across = next(
        (
            v - (v @ tangent) * tangent
            for v in (gravity, tip_load)
            if np.linalg.norm(v - (v @ tangent) * tangent) > _SMALL * max(np.linalg.norm(v), 1)
        ),
        np.asarray(rod.normal, float),
    )
    base_rotation = frame(tangent, across)
    d1 = rod.directors(n_elements)[-1 if reversed_ else 0]
    case: dict = {
        "name": "cosseratbench",
        "rod": rod_json(rod),
        "segments": int(n_elements),
        "model": model,
        "base": {"position": points[0].tolist(), "rotation": base_rotation.tolist()},
    }
    if np.linalg.norm(gravity) > 0:
        case["gravity"] = gravity.tolist()
    base_is_pin = rod.condition(base_end) is EndCondition.PINNED
    if base_is_pin and pinned_base:
        case["base"]["hold"] = "pin"
    case["tip"] = _tip(rod, tip_end, points, tip_load)
    return Mapped(case, reversed_, base_rotation, base_rotation.T @ d1, base_is_pin)


def _tip(rod: Rod, tip_end: End, points: np.ndarray, tip_load: np.ndarray) -> dict:
    condition = rod.condition(tip_end)
    if condition is EndCondition.FREE:
        return {"load": {"force": tip_load.tolist(), "frame": "world"}}
    position = points[-1].copy()
    motion = rod.motion(tip_end)
    if condition is EndCondition.PINNED:
        return {"pin": {"position": position.tolist()}}
    rotation = np.zeros(3)
    if motion is not None:
        position += np.asarray(motion.displacement[-1], float)
        rotation = np.asarray(motion.rotation[-1], float)
        if motion.slides_along is not None:
            position = _slide(rod, tip_end, points, motion.axis) + motion.displacement[-1]
    return {"pose": {"position": position.tolist(), "rotation_vector": rotation.tolist()}}


def _slide(rod: Rod, tip_end: End, points: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Where a sliding clamp's dead load T along the rod puts the straight rod's end:
    L(1 + T/EA) from the base along the chord (module docstring)."""
    chord = points[-1] - points[0]
    if np.linalg.norm(np.cross(unit(chord), axis)) > 1e-6:
        raise NotImplementedError(
            "a clamp sliding across its rod cannot be expressed in rodchain's case format"
        )
    tension = float(_load_at(rod, tip_end) @ (axis * np.sign(chord @ axis)))
    stretch, _, _ = section_stiffness(rod)
    return points[0] + rod.length * (1.0 + tension / stretch) * unit(chord)
