"""Shared fixtures: the repository's folders and the `autopark` binary the Python results
are compared with (``AUTOPARK_BIN``, else ``target/release/autopark``, else
``target/debug/autopark``). Without a binary the comparisons are skipped, except in CI
(``CI=true``), where they fail."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def autopark_bin() -> Path:
    env = os.environ.get("AUTOPARK_BIN")
    candidates = [Path(env)] if env else [ROOT / "target/release/autopark", ROOT / "target/debug/autopark"]
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    if os.environ.get("CI") == "true":
        pytest.fail(f"no autopark binary at {[str(c) for c in candidates]}")
    pytest.skip("no autopark binary built (cargo build --release -p autopark-cli)")


def run_cli(binary: Path, *args: str) -> subprocess.CompletedProcess:
    """Runs the CLI; fails the test with its output when it exits non-zero."""
    p = subprocess.run([str(binary), *args], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"autopark {' '.join(args)}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p


TIMINGS = ("wall_ms", "plan_ms", "elapsed_ms", "timing_ms")


def blank_timings(v):
    """The record with its wall-clock fields set to None: timings, not behaviour."""
    if isinstance(v, dict):
        return {k: (None if k in TIMINGS else blank_timings(x)) for k, x in v.items()}
    if isinstance(v, list):
        return [blank_timings(x) for x in v]
    return v
