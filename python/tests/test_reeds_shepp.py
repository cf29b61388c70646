"""reeds_shepp.shortest against lengths known by hand (the crate's hand cases: a single
segment that meets a lower bound is optimal) and the sampled path's end."""

from __future__ import annotations

import math

import numpy as np
import pytest

import autopark as ap


@pytest.mark.parametrize("start,goal,r,length,word", [
    ((0, 0, 0), (7, 0, 0), 2.0, 7.0, "S+"),
    ((0, 0, math.pi / 2), (0, -4.5, math.pi / 2), 1.0, 4.5, "S-"),
    ((0, 0, 0), (5.3, 5.3, math.pi / 2), 5.3, 5.3 * math.pi / 2, "L+"),
    ((0, 0, 0), (-2, -2, math.pi / 2), 2.0, math.pi, "R-"),
    ((0, 0, 0), (0, 8, math.pi), 4.0, 4 * math.pi, None),
    ((0, 0, 0), (0, 0, math.pi / 2), 1.5, 1.5 * math.pi / 2, "L+ R- L+"),
])
def test_known_lengths(start, goal, r, length, word):
    p = ap.reeds_shepp.shortest(start, goal, r)
    assert abs(p.length - length) < 1e-12
    assert abs(sum(abs(l) for _, l in p.segments) - p.length) < 1e-12
    if word is not None:
        assert p.word == word


def test_samples_end_at_the_goal():
    start, goal, r = (0.3, -1.0, 2.0), (-2.0, 1.5, -0.4), 1.2
    p = ap.reeds_shepp.shortest(start, goal, r, step=0.01)
    end = p.samples[-1]
    assert abs(end["x"] - goal[0]) < 1e-9 and abs(end["y"] - goal[1]) < 1e-9
    d = math.remainder(end["theta"] - goal[2], 2 * math.pi)
    assert abs(d) < 1e-9
    assert abs(end["s"] - p.length) < 1e-9
    # |kappa| is 1/r on arcs, 0 on straights.
    k = np.abs(p.samples["kappa"])
    assert np.all((np.abs(k - 1 / r) < 1e-12) | (k < 1e-12))


def test_bad_inputs_name_the_field():
    with pytest.raises(ap.AutoparkError, match=r"goal\.x = NaN is not finite"):
        ap.reeds_shepp.shortest((0, 0, 0), (float("nan"), 0, 0), 1.0)
    with pytest.raises(ap.AutoparkError, match="turning_radius = -1 must be > 0"):
        ap.reeds_shepp.shortest((0, 0, 0), (1, 0, 0), -1.0)
    with pytest.raises(TypeError, match="start"):
        ap.reeds_shepp.shortest("origin", (1, 0, 0), 1.0)
