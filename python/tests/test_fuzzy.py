"""fuzzy.Engine.evaluate over NumPy arrays: a closed-form case, and the shipped two-stage
controller against the Rust engine as the CLI evaluates it."""

from __future__ import annotations

import re

import numpy as np
import pytest

import autopark as ap
from conftest import run_cli

# Two clipped rectangles that never overlap: A on [0, 2] at height 1 - x/10, B on [8, 10]
# at height x/10. Their union's centroid is (1 * 2(1 - x/10) + 9 * 2(x/10)) / 2 = 1 + 0.8 x.
TWO_RECTANGLES = """Engine: two_rectangles
InputVariable: x
  enabled: true
  range: 0 10
  lock-range: false
  term: low Ramp 10 0
  term: high Ramp 0 10
OutputVariable: y
  enabled: true
  range: 0 10
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 1000
  default: -1
  term: A Trapezoid 0 0 2 2
  term: B Trapezoid 8 8 10 10
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is low then y is A
  rule: if x is high then y is B
"""


def test_closed_form_centroid():
    e = ap.fuzzy.Engine.from_fll(TWO_RECTANGLES)
    x = np.linspace(0.5, 9.5, 37)
    y = e.evaluate(x=x)["y"]
    assert y.shape == x.shape
    np.testing.assert_allclose(y, 1.0 + 0.8 * x, rtol=0, atol=1e-9)


def test_broadcasting_keeps_the_shape():
    e = ap.fuzzy.Engine.from_fll(TWO_RECTANGLES)
    x = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    y = e.evaluate(x=x)["y"]
    assert y.shape == (2, 3)
    np.testing.assert_allclose(y, 1.0 + 0.8 * x, atol=1e-9)
    assert e.evaluate(x=2.5)["y"].shape == ()


def test_shipped_controller_equals_the_cli(root, autopark_bin):
    fll = root / "controllers/paper-unoptimised.fll"
    e = ap.fuzzy.Engine.from_fll(fll)
    rng = np.random.default_rng(13)
    n = 12
    pts = {"u1": rng.uniform(-180, 180, n), "u2": rng.uniform(-180, 180, n),
           "d_e": rng.uniform(0, 30, n), "theta_e_in": rng.uniform(-180, 180, n)}
    # A large array around the sampled points: the parallel chunks must not disturb order.
    big = {k: np.concatenate([rng.uniform(-1, 1, 10_000), v]) for k, v in pts.items()}
    mine = e.evaluate(**big)
    for i in range(n):
        args = ["fuzzy", "eval", str(fll)]
        for k, v in pts.items():
            args += ["--input", f"{k}={float(v[i])!r}"]
        out = run_cli(autopark_bin, *args).stdout
        got = dict(re.findall(r"^(\w+)=(\S+)$", out, re.M))
        for name in ("theta_e", "phi"):
            assert mine[name][10_000 + i] == float(got[name]), (name, i)


def test_nan_input_names_the_variable_and_the_point():
    e = ap.fuzzy.Engine.from_fll(TWO_RECTANGLES)
    x = np.zeros(9000)
    x[8191] = np.nan
    with pytest.raises(ap.AutoparkError, match=r"point 8191.*x|x.*point 8191"):
        e.evaluate(x=x)


def test_missing_and_unknown_inputs_are_named():
    e = ap.fuzzy.Engine.from_fll(TWO_RECTANGLES)
    with pytest.raises(ap.AutoparkError, match="input `x`: missing"):
        e.evaluate()
    with pytest.raises(ap.AutoparkError, match="input `z`: no such input"):
        e.evaluate(x=1.0, z=2.0)
    with pytest.raises(TypeError, match="input `x`"):
        e.evaluate(x="one")


def test_bad_fll_names_the_line():
    with pytest.raises(ap.AutoparkError, match="line"):
        ap.fuzzy.Engine.from_fll(TWO_RECTANGLES.replace("Ramp 10 0", "Ramp ten 0"))
