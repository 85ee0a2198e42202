"""rodchain as a cosseratbench solver: equilibria through `rodchain solve`.

rodchain is quasi-static: it finds equilibria, not motion. A scenario whose result
is its dynamics (``quasi_static`` False: the pendulum, the pile) is unsupported. For a
quasi-static scenario the trajectory is the scenario's start at t = 0 and the
equilibrium in every later frame: the suite scores these experiments on their final
frame (and ``settling_residual`` on the last two, which is then exactly 0).

A pinned base needs ``base.hold = "pin"`` in the case format. Whether the binary
accepts it is probed once per binary with a tiny case; without it the pin is a
clamp whose angle in the rod's plane is searched for zero base moment (Brent's
method on M(a), a the clamp's turn about the plane's normal), for planar problems.
``last_reports`` says which was used, per rod.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np
from cosseratbench.scenario import Scenario, parallel_transport
from cosseratbench.solver import Capability, Diverged
from cosseratbench.trajectory import Trajectory
from scipy.optimize import brentq

from rodchain_cosseratbench import binary as cli
from rodchain_cosseratbench import contact
from rodchain_cosseratbench.case import Mapped, map_rod, section_stiffness

# Exit codes of `rodchain solve` (docs/case-format.md).
CONVERGED, UNSTABLE = 0, 5
# The clamp angles scanned for a sign change of the base moment [rad], about the start's.
_SCAN = np.linspace(-1.2, 1.2, 13)

_PROBE = {
    "name": "probe: a pinned base",
    "rod": {
        "length": 1.0,
        "section": {"circle": {"radius": 0.01}},
        "youngs_modulus": 1e6,
        "shear_modulus": 3e5,
        "density": 1000.0,
    },
    "segments": 8,
    "gravity": [0.0, 0.0, -9.81],
    "base": {
        "position": [0.0, 0.0, 0.0],
        "rotation": [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]],
        "hold": "pin",
    },
    "tip": {"pin": {"position": [0.8, 0.0, 0.0]}},
}


@cache
def pinned_base_supported(binary: Path) -> bool:
    """Whether ``binary`` accepts ``base.hold = "pin"``: a heavy rod pinned at both
    ends is solved, not refused as invalid input (exit 2). Cached per binary."""
    code, result = cli.solve(binary, _PROBE, timeout=60)
    return not (code == 2 and result.get("status") == "invalid")


class RodchainSolver:
    """The cosseratbench solver ``rodchain`` (entry point ``cosseratbench.solvers``).

    Options: ``binary`` (the `rodchain` executable; default $RODCHAIN, PATH, then the
    repository's release build), ``model`` (the case's ``model``, default ``auto``),
    ``time_step_scale`` (accepted as the suite requires; a quasi-static solve has no
    time step, so it changes nothing).
    """

    name = "rodchain"
    # Stretch and shear: the extensible and `full` models. Contact with a cylinder: a
    # rope held by friction alone on one (the capstan experiment, ``contact``), answered
    # as an equilibrium or "no equilibrium: it slides", never as how far it moved in time.
    # A plane is declared so that a scenario with one reaches ``run``, which says why it
    # is not mapped, rather than "no contact".
    capabilities = frozenset(
        {
            Capability.STRETCH,
            Capability.SHEAR,
            Capability.CYLINDER_CONTACT,
            Capability.PLANE_CONTACT,
        }
    )

    def __init__(
        self, binary: str | None = None, model: str = "auto", time_step_scale: float = 1.0
    ) -> None:
        self.binary = cli.find_binary(binary)
        self.model = model
        self.time_step_scale = time_step_scale
        self.backend_version = cli.version(self.binary)
        self.last_reports: list[dict] = []

    def settings(self, scenario: Scenario, *, n_elements: int, n_frames: int) -> dict:
        held = contact.held_by_contact_alone(scenario)
        return {
            "method": "quasi-static equilibrium (rodchain solve)",
            "model": "planar" if held else self.model,
            "segments": contact.SEGMENTS if held else n_elements,
            "pinned_base": "base.hold=pin"
            if pinned_base_supported(self.binary)
            else "clamp angle searched for zero base moment",
        }

    def run(self, scenario: Scenario, *, n_elements: int, n_frames: int) -> Trajectory:
        if not scenario.quasi_static:
            raise NotImplementedError(
                "rodchain solves equilibria (quasi-static); this scenario's result is its dynamics"
            )
        if any(len(rod.centerline) < 2 for rod in scenario.rods):
            raise NotImplementedError("a rod needs at least two centerline points")
        if contact.held_by_contact_alone(scenario):
            return self._run_held(scenario, n_elements, n_frames)
        if scenario.obstacles:
            for rod in scenario.rods:
                map_rod(scenario, rod, n_elements, self.model, False)  # says if no end is held
            raise NotImplementedError("obstacles are not mapped by this adapter yet")
        times = np.linspace(0.0, scenario.duration, n_frames)
        positions, directors, failures = [], [], []
        self.last_reports = []
        for index, rod in enumerate(scenario.rods):
            mapped = map_rod(
                scenario, rod, n_elements, self.model, pinned_base_supported(self.binary)
            )
            torsion = section_stiffness(rod)[2]
            result, base_rotation, report = self._solve(mapped)
            report["rod"] = index
            shape = np.asarray(result["shape"], float)
            d1 = directors_of(result, base_rotation @ mapped.d1_in_base, torsion)
            if problem := _turns_dropped(mapped, result, torsion, report):
                failures.append(f"rod {index}: {problem}")
            self.last_reports.append(report)
            if mapped.reversed:
                shape, d1 = shape[::-1], d1[::-1]
            start = rod.nodes(n_elements)
            positions.append(np.concatenate([start[None], np.repeat(shape[None], n_frames - 1, 0)]))
            directors.append(
                np.concatenate(
                    [rod.directors(n_elements)[None], np.repeat(d1[None], n_frames - 1, 0)]
                )
            )
        if failures:
            raise Diverged(
                f"{len(failures)} of {len(scenario.rods)} rods came back straight with whole "
                f"turns of twist dropped ({failures[0]})"
            )
        return Trajectory(times, tuple(positions), tuple(directors))

    def _run_held(self, scenario: Scenario, n_elements: int, n_frames: int) -> Trajectory:
        """Rods held by their contacts alone (``contact``): the equilibrium in every frame
        after the start, or :class:`contact.Slides` when there is none."""
        times = np.linspace(0.0, scenario.duration, n_frames)
        positions, directors = [], []
        self.last_reports = []
        for index, rod in enumerate(scenario.rods):
            case = contact.rope_case(scenario, rod)
            code, result = cli.solve(self.binary, case)
            report = _report(code, result)
            report.update(rod=index, segments=case["segments"], contacts=len(result.get("contacts", [])))
            self.last_reports.append(report)
            if code == contact.NO_EQUILIBRIUM:
                raise contact.Slides(
                    f"rodchain: rod {index} has no equilibrium ({result.get('message', '')}); "
                    "a quasi-static solver has no answer for how far a sliding rope moves"
                )
            _check(code, result)
            shape = contact.resampled(np.asarray(result["shape"], float), n_elements)
            start = rod.nodes(n_elements)
            positions.append(np.concatenate([start[None], np.repeat(shape[None], n_frames - 1, 0)]))
            d1 = rod.directors(n_elements)
            turned = directors_of(
                {"shape": shape.tolist(), "sections": result["sections"]},
                d1[0],
                section_stiffness(rod)[2],
            )
            directors.append(np.concatenate([d1[None], np.repeat(turned[None], n_frames - 1, 0)]))
        return Trajectory(times, tuple(positions), tuple(directors))

    def _solve(self, mapped: Mapped) -> tuple[dict, np.ndarray, dict]:
        """The converged (or unstable) result, the base rotation it has, and a report."""
        if mapped.base_pinned and "hold" not in mapped.case["base"]:
            return self._pin_by_search(mapped)
        code, result = cli.solve(self.binary, mapped.case)
        if mapped.base_pinned and code not in (CONVERGED, UNSTABLE):
            # The pin failed: the clamp-angle search answers the same problem. Said so.
            failed = result.get("status", "failed")
            base = {k: v for k, v in mapped.case["base"].items() if k != "hold"}
            try:
                result, rotation, report = self._pin_by_search(
                    replace(mapped, case=dict(mapped.case, base=base))
                )
            except NotImplementedError:
                _check(code, result)
                raise
            report["pinned_base"] = f"base.hold=pin {failed}, so {report['pinned_base']}"
            return result, rotation, report
        _check(code, result)
        rotation = mapped.base_rotation
        if "base" in result and "rotation" in result["base"]:
            rotation = np.asarray(result["base"]["rotation"], float)
        report = _report(code, result)
        if mapped.base_pinned:
            report["pinned_base"] = "base.hold=pin"
        return result, rotation, report

    def _pin_by_search(self, mapped: Mapped) -> tuple[dict, np.ndarray, dict]:
        """A pinned base as the clamp whose angle a about the plane's normal n gives
        zero base moment, M(a) = m_base · n = 0, solved by Brent's method."""
        case, r0 = mapped.case, mapped.base_rotation
        normal = r0[:, 1]
        gravity = np.asarray(case.get("gravity", [0, 0, 0]), float)
        chord = np.asarray(
            case["tip"].get("pin", {}).get("position", [0, 0, 0]), float
        ) - np.asarray(case["base"]["position"], float)
        if (
            "pin" not in case["tip"]
            or abs(gravity @ normal) > 1e-9 * max(np.linalg.norm(gravity), 1.0)
            or abs(chord @ normal) > 1e-9 * case["rod"]["length"]
        ):
            raise NotImplementedError(
                "a pinned base outside a planar pinned–pinned problem needs base.hold = pin, "
                "which this rodchain binary does not accept"
            )
        solves = {"count": 0}
        last: dict = {}

        def rotation(a: float) -> np.ndarray:
            c, s = np.cos(a), np.sin(a)
            return r0 @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

        def moment(a: float) -> float:
            trial = dict(case, base=dict(case["base"], rotation=rotation(a).tolist()))
            code, result = cli.solve(self.binary, trial)
            solves["count"] += 1
            if code not in (CONVERGED, UNSTABLE):
                return float("nan")
            last[a] = (code, result)
            return float(np.asarray(result["base_wrench"]["moment"], float) @ normal)

        values = [moment(a) for a in _SCAN]
        brackets = [
            (_SCAN[i], _SCAN[i + 1])
            for i in range(len(_SCAN) - 1)
            if np.isfinite(values[i])
            and np.isfinite(values[i + 1])
            and values[i] * values[i + 1] <= 0
        ]
        if not brackets:
            failed = sum(not np.isfinite(v) for v in values)
            raise Diverged(
                f"rodchain: no clamp angle in ±{_SCAN[-1]:.1f} rad gave zero base moment "
                f"({failed} of {len(_SCAN)} scanned solves failed)"
            )
        lo, hi = min(brackets, key=lambda b: abs(b[0] + b[1]))
        angle = brentq(moment, lo, hi, xtol=1e-13, rtol=1e-13, maxiter=100)
        if angle not in last:
            moment(angle)
        if angle not in last:
            raise Diverged("rodchain: the solve at the zero-moment clamp angle failed")
        code, result = last[angle]
        report = _report(code, result)
        report["pinned_base"] = "clamp angle searched for zero base moment"
        report["pin_search_solves"] = solves["count"]
        stiffness = (
            case["rod"]["youngs_modulus"]
            * np.pi
            * case["rod"]["section"]["circle"]["radius"] ** 4
            / 4
        )
        report["base_moment_over_EI_per_L"] = abs(
            float(np.asarray(result["base_wrench"]["moment"], float) @ normal)
        ) / (stiffness / case["rod"]["length"])
        return result, rotation(angle), report


# A rod this close to its chord (max distance / length) has no writhe to speak of, so
# its twist ψ(L) alone must carry the tip's turn about the chord.
_STRAIGHT = 1e-3


def _turns_dropped(mapped: Mapped, result: dict, torsion: float, report: dict) -> str | None:
    """What is wrong if a clamped tip turned by φ about the rod came back (nearly)
    straight with a twist ψ(L) that is not φ's turn about the chord: rodchain then
    returned the equilibrium of another problem, with whole turns dropped. None
    when the twist is kept, or the rod is bent (writhe then carries part of the
    link, and ψ(L) alone says nothing)."""
    pose = mapped.case["tip"].get("pose")
    if pose is None:
        return None
    shape = np.asarray(result["shape"], float)
    chord = shape[-1] - shape[0]
    axis = chord / np.linalg.norm(chord)
    offsets = shape - shape[0]
    sideways = np.linalg.norm(offsets - np.outer(offsets @ axis, axis), axis=1).max()
    asked = float(np.asarray(pose["rotation_vector"], float) @ axis)
    twist = float(_twist(result, torsion)[-1])
    report.update(twist_asked=asked, twist=twist, sideways=float(sideways / np.linalg.norm(chord)))
    if sideways > _STRAIGHT * np.linalg.norm(chord) or abs(twist - asked) < np.pi / 2:
        return None
    return (
        f"asked {asked:.3f} rad, returned {twist:.3f} rad, "
        f"{(asked - twist) / (2 * np.pi):.2f} turns less, status {result.get('status')}"
    )


def _check(code: int, result: dict) -> None:
    if code not in (CONVERGED, UNSTABLE) or "shape" not in result:
        raise Diverged(f"rodchain: {result.get('status')}: {result.get('message', '')}".strip())


def _report(code: int, result: dict) -> dict:
    stability = result.get("stability", {})
    return {
        "status": result.get("status"),
        "exit_code": code,
        "model": result.get("model"),
        "iterations": result.get("iterations"),
        "verdict": stability.get("verdict"),
        "min_eigenvalue": stability.get("min_eigenvalue"),
        "solve_seconds": result.get("solve_seconds"),
    }


def _twist(result: dict, torsion: float) -> np.ndarray:
    """ψ(s) = ∫₀ˢ κ_z ds, κ_z = T/GJ the section's twist rate (the torsion moment
    T of ``sections`` over GJ), by the trapezoid rule over the sections' arc lengths;
    the value at each section."""
    sections = result["sections"]
    s = np.array([section["s"] for section in sections], float)
    rate = np.array([section["moment"][2] for section in sections], float) / torsion
    return np.concatenate([[0.0], np.cumsum(np.diff(s) * (rate[1:] + rate[:-1]) / 2.0)])


def directors_of(result: dict, d1_base: np.ndarray, torsion: float) -> np.ndarray:
    """The material director d1 of each element: the base's d1 carried along the
    shape by parallel transport (the twist-free, Bishop frame), then turned about each
    element's tangent t by the twist ψ at its centre (d1 = cos ψ·b + sin ψ·t × b).

    The material frame turns at ω = κ_x d1 + κ_y d2 + κ_z t; the Bishop frame at
    t × t′, without the tangential part; so the material frame is the Bishop frame
    turned about t by ψ with ψ′ = κ_z (Bishop 1975, "There is more than one way to
    frame a curve")."""
    shape = np.asarray(result["shape"], float)
    bishop = parallel_transport(shape, d1_base)
    tangents = np.diff(shape, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    psi = _twist(result, torsion)[1:-1]  # at the element centres
    if len(psi) != len(bishop):  # sections are at s = 0, each centre, s = l
        psi = np.interp(np.linspace(0, 1, len(bishop)), np.linspace(0, 1, len(psi)), psi)
    turned = np.cos(psi)[:, None] * bishop + np.sin(psi)[:, None] * np.cross(tangents, bishop)
    return turned / np.linalg.norm(turned, axis=1, keepdims=True)
