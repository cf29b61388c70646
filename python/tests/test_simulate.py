"""simulate(...) and plan(...) against the CLI: the same record for the same scenario and
seed, and the NumPy trajectory equal to trajectory.csv to its last printed digit."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import autopark as ap
from conftest import blank_timings, run_cli

# (scenario, seed, plant): a re-plan after an event (movie 3), an occupied start with the
# realistic car, and the ideal car on the shipped lot.
CASES = [
    ("scenarios/movie3-space-taken-while-driving.toml", 3, None),
    ("scenarios/paper-lot.toml", 1, "realistic"),
    ("scenarios/paper-lot.toml", 7, "ideal"),
]

CSV_FORMAT = {"t": "{:.3f}", "x": "{:.6f}", "y": "{:.6f}", "theta": "{:.6f}", "phi": "{:.6f}", "v": "{:.4f}"}


@pytest.mark.parametrize("path,seed,plant", CASES)
def test_simulate_equals_cli_run_json(root, autopark_bin, tmp_path, path, seed, plant):
    args = ["run", str(root / path), "--seed", str(seed), "--out", str(tmp_path)]
    if plant:
        args += ["--plant", plant]
    run_cli(autopark_bin, *args)
    with open(tmp_path / "run.json") as f:
        cli = json.load(f)
    r = ap.simulate(ap.Scenario.from_toml(root / path), seed=seed, plant=plant)
    mine = r.to_dict()
    assert list(mine) == list(cli), "same fields in the same order"
    assert blank_timings(mine) == blank_timings(cli)
    assert len(cli["steps"]) > 100

    # The trajectory against trajectory.csv, every printed digit.
    with open(tmp_path / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = r.trajectory
    assert len(rows) == len(t)
    for name, fmt in CSV_FORMAT.items():
        printed = [row[name] for row in rows]
        assert [fmt.format(v) for v in t[name]] == printed, name
    assert [str(g) for g in t["gear"]] == [row["gear"] for row in rows]


def test_simulate_from_dict_is_the_same_run(root):
    sc = ap.Scenario.from_toml(root / "scenarios/paper-lot.toml")
    again = ap.Scenario.from_dict(sc.to_dict())
    a = ap.simulate(sc, seed=2).to_dict()
    b = ap.simulate(again, seed=2).to_dict()
    assert blank_timings(a) == blank_timings(b)
    assert a["outcome"] in ("parked", "failed", "timeout")


def test_plan_equals_cli_plan_json(root, autopark_bin, tmp_path):
    path = root / "scenarios/paper-lot.toml"
    run_cli(autopark_bin, "plan", str(path), "--seed", "4", "--population", "12",
            "--generations", "15", "--out", str(tmp_path))
    with open(tmp_path / "plan.json") as f:
        cli = json.load(f)
    p = ap.plan(ap.Scenario.from_toml(path), seed=4, population=12, generations=15)
    assert p.to_dict() == cli
    assert len(p.history) == 15
    # The path array holds every pose of plan.json's segments, in order.
    poses = [q for s in cli["segments"] for q in s["poses"]]
    assert np.array_equal(np.column_stack([p.path["x"], p.path["y"], p.path["theta"]]), np.array(poses))
    with open(tmp_path / "history.csv", newline="") as f:
        hist = list(csv.DictReader(f))
    assert len(hist) == len(p.history)
    fmt = {"best": "{:.6f}", "mean": "{:.6f}", "worst": "{:.6f}", "best_length_m": "{:.4f}",
           "best_steer_sum_rad": "{:.4f}"}
    for name, f_ in fmt.items():
        assert [f_.format(v) for v in p.history[name]] == [h[name] for h in hist], name
    assert [str(g) for g in p.history["generation"]] == [h["generation"] for h in hist]
