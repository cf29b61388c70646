"""``plan`` and ``simulate``: the CLI's ``autopark plan`` and ``autopark run`` from Python,
their records as dicts (equal to ``plan.json`` and ``run.json``) and NumPy arrays."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, Optional, Sequence, Union

import numpy as np

from . import _native
from ._files import text_or_file
from .scenario import Scenario

ControllerArg = Union[None, str, "os.PathLike[str]"]

#: Columns of :attr:`SimResult.trajectory` (``trajectory.csv``'s, then the controller's).
TRAJECTORY_DTYPE = np.dtype([
    ("t", "f8"), ("x", "f8"), ("y", "f8"), ("theta", "f8"), ("phi", "f8"), ("v", "f8"),
    ("gear", "U7"), ("plan", "i8"), ("segment", "i8"), ("d_e", "f8"), ("u1", "f8"),
    ("u2", "f8"),
])

#: Columns of :attr:`PlanResult.path`: every pose of the planned path.
PATH_DTYPE = np.dtype([("x", "f8"), ("y", "f8"), ("theta", "f8"), ("gear", "U7"), ("segment", "i8")])


def _check_scenario(scenario: object) -> Scenario:
    if not isinstance(scenario, Scenario):
        raise TypeError(
            f"argument `scenario`: expected autopark.Scenario, got {type(scenario).__name__}"
        )
    return scenario


def _seed(seed: Optional[int]) -> Optional[int]:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"argument `seed`: expected an int, got {type(seed).__name__}")
    if not 0 <= int(seed) < 2**64:
        raise _native.AutoparkError(f"argument `seed` = {seed}: must lie in [0, 2^64)")
    return int(seed)


def _float(name: str, value: Optional[float]) -> Optional[float]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"argument `{name}`: expected a number, got {type(value).__name__}")
    return float(value)


def controller_text(controller: ControllerArg, scenario: Scenario) -> tuple:
    """``(fll_text or None, name)``: the controller given (a path or FLL text), else the
    scenario's, else None (the paper's unoptimised one, built in)."""
    if controller is None:
        f = scenario.controller_file()
        if f is None:
            return None, ""
        controller = f
    text, name, _ = text_or_file(controller, "controller", (".fll",))
    return text, name


class SimResult:
    """One closed-loop run. :meth:`to_dict` is the CLI's ``run.json`` for the same
    scenario, seed, plant and controller; :attr:`trajectory` is every step as a NumPy
    structured array (``trajectory.csv``'s columns ``t, x, y, theta, phi, v, gear``, then
    ``plan, segment, d_e, u1, u2``)."""

    def __init__(self, text: str) -> None:
        self._text = text
        self._record = json.loads(text)
        steps = self._record["steps"]
        self.trajectory = np.array(
            [tuple(s[k] for k in TRAJECTORY_DTYPE.names) for s in steps], dtype=TRAJECTORY_DTYPE
        )

    def to_dict(self) -> Dict[str, Any]:
        """The record as ``run.json`` holds it (a fresh copy; ``wall_ms`` is this run's)."""
        return json.loads(self._text)

    def __getattr__(self, name: str) -> Any:
        # outcome, reason, space, replans, gear_changes, length_m, collisions,
        # guard_stops, touching_motions, final_error_m, final_error_deg, ...
        rec = self.__dict__.get("_record")
        if rec is not None and name in rec and name != "steps":
            v = rec[name]
            return math.nan if v is None and name.endswith(("_m", "_deg")) else v
        raise AttributeError(name)

    def __repr__(self) -> str:
        r = self._record
        return (f"SimResult(outcome={r['outcome']!r}, space={r['space']!r}, "
                f"steps={len(self.trajectory)}, length_m={r['length_m']:.2f})")


class PlanResult:
    """One GA plan from the start. :meth:`to_dict` is the CLI's ``plan.json``;
    :attr:`path` every pose of the path; :attr:`history` the GA's generations (Fig. 26)."""

    def __init__(self, text: str) -> None:
        d = json.loads(text)
        self._plan_text = json.dumps(d["plan"])
        self._plan = d["plan"]
        self.routes_offered: int = d["routes_offered"]
        rows = []
        for k, seg in enumerate(self._plan["segments"]):
            rows.extend((p[0], p[1], p[2], seg["gear"], k) for p in seg["poses"])
        self.path = np.array(rows, dtype=PATH_DTYPE)
        hist = d["history"]
        names = list(hist[0].keys()) if hist else ["generation"]
        self.history = np.array(
            [tuple(h[n] for n in names) for h in hist],
            dtype=[(n, "i8" if n == "generation" else "f8") for n in names],
        )

    def to_dict(self) -> Dict[str, Any]:
        """The plan as ``plan.json`` holds it (a fresh copy)."""
        return json.loads(self._plan_text)

    @property
    def space(self) -> str:
        """The target space."""
        return self._plan["space"]

    @property
    def route(self) -> list:
        """The kernel's transitions of the chosen route."""
        return list(self._plan["route"])

    @property
    def length_m(self) -> float:
        """D, metres."""
        return self._plan["length_m"]

    @property
    def gear_changes(self) -> int:
        """N_g, the runs of one gear."""
        return self._plan["gear_changes"]

    @property
    def fitness(self) -> float:
        """Eq. 11 fitness in the final population."""
        return self._plan["fitness"]

    def __repr__(self) -> str:
        return f"PlanResult(space={self.space!r}, length_m={self.length_m:.2f}, gear_changes={self.gear_changes})"


def plan(scenario: Scenario, seed: Optional[int] = None, *, population: Optional[int] = None,
         generations: Optional[int] = None, weights: Optional[Sequence[float]] = None,
         time_limit_s: Optional[float] = None) -> PlanResult:
    """Plans from the scenario's start as ``autopark plan`` does (the kernel's routes,
    hybrid A* connections, the GA of Eq. 11). ``seed``, ``population``, ``generations``
    and ``weights`` (W1, W2, W3) default to the scenario's."""
    _check_scenario(scenario)
    w = None
    if weights is not None:
        w = [_float("weights", x) for x in weights]
        if len(w) != 3:
            raise _native.AutoparkError(f"argument `weights` = {list(weights)}: expected three numbers W1, W2, W3")
    return PlanResult(_native.plan(scenario, _seed(seed), population, generations, w,
                                   _float("time_limit_s", time_limit_s)))


def simulate(scenario: Scenario, seed: Optional[int] = None, *, plant: Optional[str] = None,
             controller: ControllerArg = None, guard: bool = True,
             curvature_reserve: Optional[float] = None) -> SimResult:
    """Plans, drives and re-plans as ``autopark run`` does. ``seed`` defaults to the
    scenario's; ``plant`` is ``"ideal"``, ``"realistic"`` or ``"harsh"`` (default the
    scenario's ``[plant]``); ``controller`` an FLL file or FLL text (default the
    scenario's, else the paper's unoptimised one); ``guard=False`` is ``--no-guard``."""
    _check_scenario(scenario)
    if plant is not None and not isinstance(plant, str):
        raise TypeError(f"argument `plant`: expected a str, got {type(plant).__name__}")
    fll, name = controller_text(controller, scenario)
    return SimResult(_native.simulate(scenario, _seed(seed), plant, fll, name, bool(guard),
                                      _float("curvature_reserve", curvature_reserve)))
