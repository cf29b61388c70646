"""Reeds-Shepp shortest paths (crate ``reeds_shepp``)."""

from __future__ import annotations

from typing import List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from . import _native

#: Columns of :attr:`Path.samples`.
SAMPLE_DTYPE = np.dtype([("x", "f8"), ("y", "f8"), ("theta", "f8"), ("kappa", "f8"), ("s", "f8")])


class Path(NamedTuple):
    """A Reeds-Shepp path: its total ``length`` (m), its ``word`` (e.g. ``"L+S+R+"``), its
    ``segments`` ``(steer, length_m)`` with steer ``"L"``, ``"S"`` or ``"R"`` and the length
    negative in reverse, and ``samples`` along it (empty unless a ``step`` was given)."""

    length: float
    word: str
    segments: List[Tuple[str, float]]
    samples: np.ndarray


def _pose(name: str, p: Sequence[float]) -> Tuple[float, float, float]:
    try:
        x, y, th = (float(v) for v in p)
    except (TypeError, ValueError):
        raise TypeError(f"argument `{name}`: expected (x, y, theta_rad)") from None
    return x, y, th


def shortest(start: Sequence[float], goal: Sequence[float], radius: float,
             step: Optional[float] = None) -> Path:
    """The shortest path from ``start`` to ``goal`` (``(x_m, y_m, theta_rad)``) for a car
    of turning radius ``radius`` (m); sampled every ``step`` m when given. Non-finite
    inputs and a radius <= 0 raise :class:`autopark.AutoparkError` naming the field."""
    if isinstance(radius, bool) or not isinstance(radius, (int, float, np.floating, np.integer)):
        raise TypeError(f"argument `radius`: expected a number, got {type(radius).__name__}")
    length, word, segs, samples = _native.rs_shortest(
        _pose("start", start), _pose("goal", goal), float(radius),
        None if step is None else float(step))
    arr = np.array([tuple(s) for s in samples], dtype=SAMPLE_DTYPE)
    return Path(length, word, [tuple(s) for s in segs], arr)
