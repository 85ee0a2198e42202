"""`python -m rodchain_cosseratbench run`: the suite's experiments, scored by the suite.

Each variant is run by the suite's own ``cosseratbench.experiment.run`` (its warm-up,
its timing, its metrics), for every solver asked for; this module only chooses the
variants and prints what came back, with rodchain's errors against exact answers
where the suite's reference is a simplification (``exact``).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from dataclasses import dataclass, field

import numpy as np
from cosseratbench import registry
from cosseratbench.experiment import COMPLETED, Experiment, Result, run
from cosseratbench.metrics import max_distance_to_curve
from cosseratbench.variations import variants as suite_variants

from rodchain_cosseratbench import exact


@dataclass
class Row:
    """One experiment × solver: its variants' results, and rodchain's notes."""

    experiment: str
    solver: str
    results: list[Result] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    exact_errors: list[dict] = field(default_factory=list)


def variant_values(experiment: Experiment, kind: str) -> list[dict[str, float]]:
    """``grid``: every combination of the declared parameter values; ``suite``: the
    suite's own variants (the ordinary case, then one parameter changed at a time);
    ``default``: the ordinary case alone."""
    if kind == "default" or not experiment.parameters:
        return [{}]
    if kind == "suite":
        names = [p.name for p in experiment.parameters]
        return [dict(v.parameters) for v in suite_variants(experiment, names)]
    names = [p.name for p in experiment.parameters]
    grid = itertools.product(*(p.values for p in experiment.parameters))
    return [dict(zip(names, values)) for values in grid]


def primary_metric(experiment: Experiment) -> str | None:
    """The experiment's first metric other than ``settling_residual``."""
    return next((m for m in experiment.metrics if m != "settling_residual"), None)


def run_row(experiment: Experiment, solver, solver_name: str, kind: str, n: int | None) -> Row:
    row = Row(experiment.name, solver_name)
    every = variant_values(experiment, kind)
    if experiment.requires - solver.capabilities:
        # Every variant is unsupported alike: the suite checks this before building one.
        every = every[:1]
        if kind != "default" and experiment.parameters:
            row.notes.append("the ordinary variant run alone: every variant needs the same")
    for values in every:
        try:
            experiment.scenario_for(**values)
        except Exception as error:  # noqa: BLE001 (the suite's own build failed: no solver ran)
            row.notes.append(f"{_variant(values)} not built by the suite ({error})")
            continue
        if hasattr(solver, "last_reports"):
            solver.last_reports = []
        result = run(experiment, solver, values=values, n_elements=n)
        row.results.append(result)
        if result.outcome == COMPLETED:
            _exact_errors(row, experiment, result)
        if solver_name == "rodchain":
            _rodchain_notes(row, experiment, result, list(getattr(solver, "last_reports", [])))
    return row


def _exact_errors(row: Row, experiment: Experiment, result: Result) -> None:
    """The suite's own metrics of a completed run, measured against the exact answer
    where the suite's reference is a simplification (``exact``)."""
    scenario = experiment.scenario_for(**result.values)
    if experiment.name == "cantilever":
        rod = scenario.rods[0]
        force = float(-sum(p.force[2] for p in rod.loads))
        stiffness = rod.material.youngs_modulus * rod.second_moment_of_area
        reference = exact.elastica_tip_deflection(force, rod.length, stiffness)
        tip = -result.trajectory.positions[0][-1, -1, 2]
        row.exact_errors.append(
            {"values": result.values, "tip_deflection_error": abs(tip - reference) / reference}
        )
    if experiment.name == "catenary":
        row.exact_errors.append(_catenary_exact(scenario, result))


def _rodchain_notes(row: Row, experiment: Experiment, result: Result, reports: list) -> None:
    if reports and any("pinned_base" in r for r in reports):
        used = reports[0]["pinned_base"]
        where = f" at {_variant(result.values)}" if ", so " in used else ""
        row.notes.append(f"pinned base: {used}{where}")
    if experiment.name == "twist" and reports:
        kept = [r for r in reports if "twist_asked" in r and abs(r["twist"] - r["twist_asked"]) < 1]
        row.notes.append(
            f"tension {result.values.get('tension'):g}: {len(kept)} of {len(reports)} rods "
            "kept their twist"
            + ("; verdicts of those: " + ", ".join(str(r["verdict"]) for r in kept) if kept else "")
        )


def _catenary_exact(scenario, result: Result) -> dict:
    """The suite's shape and sag errors of rodchain's final shape, measured against
    the heavy elastica (bending included) instead of the elastic catenary."""
    from cosseratbench.experiments.catenary import _reference

    rod = scenario.rods[0]
    span = rod.centerline[-1][0] - rod.centerline[0][0]
    weight = rod.material.density * rod.area * float(np.linalg.norm(scenario.gravity))
    curve, _ = exact.heavy_elastica(
        span,
        rod.length,
        weight,
        rod.material.youngs_modulus * rod.second_moment_of_area,
        rod.material.youngs_modulus * rod.area,
        _reference(scenario),
    )
    nodes = result.trajectory.positions[0][-1]
    lowest = curve[:, 2].min()
    return {
        "values": result.values,
        "shape_error": max_distance_to_curve(nodes, curve) / rod.length,
        "sag_error": abs(nodes[:, 2].min() - lowest) / abs(lowest),
    }


def _variant(values) -> str:
    return ", ".join(f"{k}={v:g}" for k, v in values.items()) or "default"


def _cell(values: list[float]) -> str:
    finite = [v for v in values if np.isfinite(v)]
    if not finite:
        return "n/a" if values else "–"
    if len(finite) == 1:
        return f"{finite[0]:.2g}"
    return f"{np.median(finite):.2g} ({max(finite):.2g})"


def table(rows: list[Row], experiments: dict[str, Experiment]) -> str:
    lines = [
        "| experiment | solver | variants | completed | metric: median (max) | time (s) | note |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        metric = primary_metric(experiments[row.experiment])
        done = [r for r in row.results if r.outcome == COMPLETED]
        values = [r.metrics.get(metric, float("nan")) for r in done] if metric else []
        seconds = sum(r.wall_time or 0.0 for r in done)
        note = _note(row)
        cell = f"{metric} {_cell(values)}" if metric else "–"
        lines.append(
            f"| {row.experiment} | {row.solver} | {len(row.results)} | {len(done)} | "
            f"{cell} | {seconds:.2f} | {note} |"
        )
    return "\n".join(lines)


def _note(row: Row) -> str:
    outcomes = {}
    for r in row.results:
        if r.outcome != COMPLETED:
            reason = "; ".join(r.missing) if r.missing else (r.failure or "")
            outcomes.setdefault(f"{r.outcome}: {reason[:160]}", 0)
            outcomes[f"{r.outcome}: {reason[:160]}"] += 1
    parts = [f"{k} (×{v})" if v > 1 else k for k, v in outcomes.items()]
    parts += sorted(set(row.notes))
    return "; ".join(parts).replace("|", "/")


def exact_table(rows: list[Row]) -> str:
    lines = [
        (
            "| experiment | variant | solver | metric | against the suite's reference "
            "| against the exact answer |"
        ),
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        done = [r for r in row.results if r.outcome == COMPLETED]
        for errors, result in zip(row.exact_errors, done):
            for metric in ("tip_deflection_error", "shape_error", "sag_error"):
                if metric in errors:
                    lines.append(
                        f"| {row.experiment} | {_variant(errors['values'])} | {row.solver} | "
                        f"{metric} | {result.metrics[metric]:.2e} | {errors[metric]:.2e} |"
                    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rodchain_cosseratbench")
    commands = parser.add_subparsers(dest="command", required=True)
    run_parser = commands.add_parser("run", help="run experiments and print the tables")
    run_parser.add_argument("experiment", nargs="*", help="experiments (default: all)")
    run_parser.add_argument(
        "--solver",
        action="append",
        help="a solver to run, NAME or NAME:EXPERIMENT,... to run it on those alone "
        "(default: rodchain); repeatable",
    )
    run_parser.add_argument(
        "--variants",
        choices=("grid", "suite", "default"),
        default="grid",
        help="grid: every combination of parameter values (default); suite: one change at a "
        "time; default: the ordinary case",
    )
    run_parser.add_argument("--n-elements", type=int, help="default: each experiment's own")
    run_parser.add_argument("--binary", help="the rodchain executable (default: $RODCHAIN, PATH)")
    run_parser.add_argument("--json", help="also write every result summary to this file")
    args = parser.parse_args(argv)

    names = args.experiment or registry.names(registry.EXPERIMENTS)
    experiments = {name: registry.load_experiment(name) for name in names}
    rows = []
    for spec in args.solver or ["rodchain"]:
        solver_name, _, only = spec.partition(":")
        if solver_name == "rodchain" and args.binary:
            from rodchain_cosseratbench.solver import RodchainSolver

            solver = RodchainSolver(binary=args.binary)
        else:
            solver = registry.load_solver(solver_name)
        for name in [n for n in names if not only or n in only.split(",")]:
            started = time.perf_counter()
            rows.append(
                run_row(experiments[name], solver, solver_name, args.variants, args.n_elements)
            )
            took = time.perf_counter() - started
            print(f"ran {name} with {solver_name} in {took:.1f} s", file=sys.stderr, flush=True)
    print(table(rows, experiments))
    if any(row.exact_errors for row in rows):
        print()
        print(exact_table(rows))
    if args.json:
        with open(args.json, "w") as out:
            json.dump([r.summary() for row in rows for r in row.results], out, indent=1)
    return 0
