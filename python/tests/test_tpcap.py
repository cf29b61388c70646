"""tpcap.load / solve / score against `autopark tpcap` and `autopark tpcap-score` on the
shipped benchmark case (shared/benchmarks/tpcap beside the repository)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import autopark as ap
from conftest import blank_timings, run_cli


@pytest.fixture(scope="module")
def case_path(root):
    p = root.parent / "shared/benchmarks/tpcap/Case1.csv"
    if not p.is_file():
        pytest.skip(f"no TPCAP case at {p}")
    return p


def test_solve_and_score_equal_the_cli(case_path, autopark_bin, tmp_path):
    run_cli(autopark_bin, "tpcap", str(case_path), "--out", str(tmp_path))
    case = ap.tpcap.load(case_path)
    sol = ap.tpcap.solve(case)
    assert sol.solution_csv == (tmp_path / "solution.csv").read_text()
    with open(tmp_path / "score.json") as f:
        cli_score = json.load(f)
    assert blank_timings(sol.score()) == blank_timings(cli_score)
    assert cli_score["reached"] is True
    with open(tmp_path / "run.json") as f:
        assert blank_timings(sol.record) == blank_timings(json.load(f))
    with open(tmp_path / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(sol.trajectory)
    # The pose columns are written to 1e-10 (spread steering steps are 5e-5 m long),
    # the rest to 1e-6.
    columns = [("t", 10), ("x", 10), ("y", 10), ("theta", 10)]
    columns += [("v", 6), ("phi", 6), ("a", 6), ("omega", 6)]
    for name, digits in columns:
        assert [f"{v:.{digits}f}" for v in sol.trajectory[name]] == [r[name] for r in rows], name
    # An array scores as the same rows do.
    assert blank_timings(ap.tpcap.score(case, sol.solution)) == blank_timings(cli_score)


def test_refine_false_is_the_cli_without_refinement(case_path, autopark_bin, tmp_path):
    # The time-optimal refinement is on by default; refine=False submits the smoothed
    # path as timed, as `autopark tpcap --no-refine` does, and takes longer.
    run_cli(autopark_bin, "tpcap", str(case_path), "--no-refine", "--out", str(tmp_path))
    case = ap.tpcap.load(case_path)
    plain = ap.tpcap.solve(case, refine=False)
    assert plain.solution_csv == (tmp_path / "solution.csv").read_text()
    refined = ap.tpcap.solve(case)
    assert refined.score()["execution_s"] < plain.score()["execution_s"]


def test_a_bad_solution_row_is_named(case_path):
    case = ap.tpcap.load(case_path)
    rows = np.array([[0.0, 1.0, 2.0, 0.0], [0.1, np.nan, 2.0, 0.0]])
    with pytest.raises(ap.AutoparkError, match="line 3"):
        ap.tpcap.score(case, rows)
