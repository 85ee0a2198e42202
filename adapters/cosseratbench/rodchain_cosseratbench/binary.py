"""Finding the `rodchain` binary and running `rodchain solve` on one case.

The adapter talks to rodchain only through its machine interface, the JSON case
format (docs/case-format.md in the repository): one case on standard input
(`rodchain solve -`), one JSON result on standard output, the exit code saying
whether the solve converged (0), was found unstable (5) or was refused (2).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

# The variable that names the binary; it wins over PATH and the repository's build.
ENV = "RODCHAIN"
# Where `cargo build --release` leaves it, relative to this file in the repository.
_REPOSITORY_BUILD = Path(__file__).resolve().parents[3] / "target" / "release" / "rodchain"


class BinaryNotFound(FileNotFoundError):
    """No `rodchain` binary: not named by $RODCHAIN, not on PATH, not built."""


def find_binary(explicit: str | os.PathLike[str] | None = None) -> Path:
    """The `rodchain` binary: ``explicit``, else $RODCHAIN, else `rodchain` on PATH,
    else the repository's `target/release/rodchain` (built by `cargo build --release`)."""
    for candidate, source in (
        (explicit, "the binary option"),
        (os.environ.get(ENV), f"${ENV}"),
    ):
        if candidate:
            path = Path(candidate)
            if not (path.is_file() and os.access(path, os.X_OK)):
                raise BinaryNotFound(f"{source} names {path}, which is not an executable file")
            return path
    on_path = shutil.which("rodchain")
    if on_path:
        return Path(on_path)
    if _REPOSITORY_BUILD.is_file() and os.access(_REPOSITORY_BUILD, os.X_OK):
        return _REPOSITORY_BUILD
    raise BinaryNotFound(
        "no rodchain binary: build it with `cargo build --release` in the repository, "
        f"put it on PATH, or name it in ${ENV}"
    )


def solve(binary: Path, case: dict, timeout: float = 600.0) -> tuple[int, dict]:
    """Run `rodchain solve -` on ``case``; the exit code and the parsed result.

    A result that is not JSON (a crash) comes back as ``{"status": "crashed", ...}``
    with the process's standard error as the message, never as an exception, so that
    the caller decides what a failure means for the experiment.
    """
    process = subprocess.run(
        [str(binary), "solve", "-"],
        input=json.dumps(case),
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
    try:
        result = json.loads(process.stdout)
    except json.JSONDecodeError:
        result = {"status": "crashed", "message": process.stderr.strip()[-2000:]}
    return process.returncode, result


def version(binary: Path) -> str | None:
    """`rodchain --version`'s answer, e.g. ``rodchain 0.1.0``; None if it gives none."""
    try:
        process = subprocess.run(
            [str(binary), "--version"], capture_output=True, text=True, timeout=30, check=False
        )
    except OSError:
        return None
    return process.stdout.strip() or None
