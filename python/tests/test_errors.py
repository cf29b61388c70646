"""Bad input from Python is a Python exception carrying the library's message (the field,
the value and the rule), never a crash of the interpreter."""

from __future__ import annotations

import math

import pytest

import autopark as ap


@pytest.fixture(scope="module")
def lot(root):
    return ap.Scenario.from_toml(root / "scenarios/paper-lot.toml")


def test_a_bad_field_in_toml_is_named(root):
    text = (root / "scenarios/paper-lot.toml").read_text()
    bad = text.replace('id = "S1"', 'id = "S1"\nwidth_m = -2.5', 1)
    assert bad != text
    with pytest.raises(ap.AutoparkError, match=r"field `spaces\[0\]\.width_m` = -2\.5: must be a positive finite number"):
        ap.Scenario.from_toml(bad)


def test_a_missing_field_is_named(lot):
    d = lot.to_dict()
    del d["drivable"]
    with pytest.raises(ap.AutoparkError, match="missing field `drivable`"):
        ap.Scenario.from_dict(d)


def test_nan_is_refused_with_its_field(lot):
    d = lot.to_dict()
    d["start"]["x"] = math.nan
    with pytest.raises(ap.AutoparkError, match="field `start`.*must be finite"):
        ap.Scenario.from_dict(d)
    d = lot.to_dict()
    d["spaces"][1]["length_m"] = math.nan
    with pytest.raises(ap.AutoparkError, match=r"spaces\[1\]\.length_m"):
        ap.Scenario.from_dict(d)


def test_a_wrong_type_is_named(lot):
    d = lot.to_dict()
    d["seed"] = "seven"
    with pytest.raises(ap.AutoparkError, match="field `seed`.*integer"):
        ap.Scenario.from_dict(d)
    d = lot.to_dict()
    d["spaces"][2]["width_m"] = [1, 2]
    with pytest.raises(ap.AutoparkError, match=r"field `spaces\[2\]\.width_m`"):
        ap.Scenario.from_dict(d)
    with pytest.raises(TypeError, match="scenario"):
        ap.simulate("scenarios/paper-lot.toml")
    with pytest.raises(TypeError, match="seed"):
        ap.simulate(lot, seed=1.5)
    with pytest.raises(TypeError, match="data"):
        ap.Scenario.from_dict([1, 2, 3])


def test_an_unknown_field_is_refused(lot):
    d = lot.to_dict()
    d["spaces"][0]["colour"] = "red"
    with pytest.raises(ap.AutoparkError, match="unknown field `colour`"):
        ap.Scenario.from_dict(d)


def test_bad_arguments_name_the_argument(lot):
    with pytest.raises(ap.AutoparkError, match="argument `plant` = `jet`: expected one of ideal, realistic, harsh"):
        ap.simulate(lot, plant="jet")
    with pytest.raises(ap.AutoparkError, match="argument `seed` = -1"):
        ap.simulate(lot, seed=-1)
    with pytest.raises(ap.AutoparkError, match=r"argument `curvature_reserve` = NaN: must lie in \[0, 0.5\)"):
        ap.simulate(lot, curvature_reserve=math.nan)
    with pytest.raises(ap.AutoparkError, match="population 1000 x generations 100000"):
        ap.plan(lot, population=1000, generations=100_000)
    with pytest.raises(ap.AutoparkError, match="controller"):
        ap.simulate(lot, controller="Engine: nothing\n")


@pytest.mark.parametrize("runs", [0, 10**8, 10**30])
def test_huge_or_empty_runs_are_refused(lot, runs):
    with pytest.raises(ap.AutoparkError, match=f"argument `runs` = {runs}: must lie in"):
        ap.batch.run(lot, runs=runs)


def test_bad_batch_settings_name_the_setting(lot):
    with pytest.raises(ap.AutoparkError, match="argument `events_rate` = 2: must be a probability"):
        ap.batch.run(lot, runs=3, events_rate=2.0)
    with pytest.raises(ap.AutoparkError, match="noise"):
        ap.batch.run(lot, runs=3, noise={"pose_m": -1.0})
    with pytest.raises(ap.AutoparkError, match="engine"):
        ap.batch.run(lot, runs=3, engine="spark")


def test_missing_files_are_named(tmp_path):
    with pytest.raises(ap.AutoparkError, match="nowhere.toml: cannot read"):
        ap.Scenario.from_toml(tmp_path / "nowhere.toml")
    with pytest.raises(ap.AutoparkError, match="nowhere.csv: cannot read"):
        ap.tpcap.load(tmp_path / "nowhere.csv")
