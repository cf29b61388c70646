"""autopark.batch.run: the rows of `autopark batch` for the same arguments, on the local
engine and on a local Ray (2 CPUs) with uneven chunks."""

from __future__ import annotations

import csv
import importlib.util
import os

import pytest

import autopark as ap
from conftest import run_cli

RUNS, SEED = 14, 5
CLI_ARGS = ["--runs", str(RUNS), "--seed", str(SEED), "--random-start", "--random-occupancy", "0.5",
            "--events-rate", "0.3", "--noise", "pose_m=0.02,heading_deg=0.5"]
PY_ARGS = dict(runs=RUNS, seed=SEED, random_start=True, random_occupancy=0.5, events_rate=0.3,
               noise={"pose_m": 0.02, "heading_deg": 0.5})


def without_plan_ms(rows):
    """Rows with the planning wall time left out: a timing, not behaviour."""
    i = rows[0].index("plan_ms")
    return [r[:i] + r[i + 1:] for r in rows]


@pytest.fixture(scope="module")
def cli_rows(root, autopark_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    run_cli(autopark_bin, "batch", str(root / "scenarios/paper-lot.toml"), *CLI_ARGS, "--out", str(out))
    with open(out / "batch.csv", newline="") as f:
        return list(csv.reader(f))


@pytest.fixture(scope="module")
def lot(root):
    return ap.Scenario.from_toml(root / "scenarios/paper-lot.toml")


def test_local_rows_equal_the_cli(cli_rows, lot):
    res = ap.batch.run(lot, **PY_ARGS)
    assert len(cli_rows) == RUNS + 1
    assert without_plan_ms(res.csv_rows()) == without_plan_ms(cli_rows)
    outcomes = {r[1] for r in cli_rows[1:]}
    assert "parked" in outcomes
    assert res.columns["length_m"].shape == (RUNS,)


def test_chunks_in_any_split_equal_the_whole(lot):
    whole = ap.batch.run(lot, **PY_ARGS)
    from autopark.batch import _args, _chunk
    args = _args(lot, RUNS, SEED, PY_ARGS["noise"], True, 0.5, 0.3, "neighbours", None, True,
                 "fuzzy-ff", None, None)
    parts = _chunk(lot, args, 9, 14, 1) + _chunk(lot, args, 0, 9, 2)
    parts = parts[5:] + parts[:5]
    assert strip(parts) == strip(whole.rows)


def strip(rows):
    """Rows without plan_ms, NaN (None in JSON) as one comparable token."""
    def norm(v):
        return "NaN" if v is None or (isinstance(v, float) and v != v) else v
    return [{k: norm(v) for k, v in r.items() if k != "plan_ms"} for r in rows]


@pytest.mark.skipif(importlib.util.find_spec("ray") is None and os.environ.get("CI") != "true",
                    reason="ray is not installed (pip install ./python[ray])")
def test_ray_rows_equal_the_cli(cli_rows, lot):
    import ray

    ray.init(num_cpus=2, include_dashboard=False, ignore_reinit_error=True, log_to_driver=False)
    try:
        res = ap.batch.run(lot, **PY_ARGS, engine="ray", chunk_size=4)
    finally:
        ray.shutdown()
    assert without_plan_ms(res.csv_rows()) == without_plan_ms(cli_rows)


def test_the_package_does_not_import_ray():
    import subprocess
    import sys

    code = "import sys, autopark; autopark.batch; print('ray' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
