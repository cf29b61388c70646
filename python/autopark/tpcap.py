"""TPCAP cases (the Trajectory Planning Competition for Automated Parking): read a case,
solve it as ``autopark tpcap`` does, score a solution as ``autopark tpcap-score`` does."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Union

import numpy as np

from . import _native
from ._files import read_text, text_or_file

#: Columns of :attr:`Solution.trajectory` (``trajectory.csv``'s; gear +1 forward, -1 reverse).
TRAJECTORY_DTYPE = np.dtype([(n, "f8") for n in ("t", "x", "y", "theta", "v", "phi", "a", "omega")] + [("gear", "i1")])


class Case:
    """A TPCAP case as read from its file (the file's coordinates)."""

    __slots__ = ("_data",)

    def __init__(self, data: Dict[str, Any]) -> None:
        self._data = data

    @property
    def name(self) -> str:
        """The case's name (its file)."""
        return self._data["name"]

    def to_dict(self) -> Dict[str, Any]:
        """The case's fields."""
        return json.loads(json.dumps(self._data))

    def __getstate__(self) -> Dict[str, Any]:
        return self._data

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self._data = state

    def __repr__(self) -> str:
        return f"tpcap.Case({self.name!r})"


class Solution:
    """A solved case: the planned, timed trajectory (what TPCAP scores), the submission
    rows ``t, x, y, theta`` as ``solution.csv`` holds them, and the drive of that
    trajectory on the plant (``record``, the CLI's ``run.json``)."""

    def __init__(self, case: Case, d: Dict[str, Any]) -> None:
        self.case = case
        self.record: Dict[str, Any] = d["record"]
        self.trajectory = np.array([tuple(r) for r in d["trajectory"]], dtype=TRAJECTORY_DTYPE)
        self.solution_csv: str = d["solution_csv"]
        rows = [line.split(",") for line in self.solution_csv.strip().splitlines()[1:]]
        self.solution = np.array(rows, dtype=np.float64).reshape(len(rows), 4)

    def score(self, **limits: float) -> Dict[str, Any]:
        """The submission's TPCAP score (``score.json``), as the CLI scores it."""
        return score(self.case, self, **limits)

    def __repr__(self) -> str:
        return f"tpcap.Solution({self.case.name!r}, rows={len(self.solution)})"


def load(path: Union[str, "os.PathLike[str]"]) -> Case:
    """Reads a TPCAP case file; errors name the file, the token and the line."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"argument `path`: expected a path, got {type(path).__name__}")
    name = os.fspath(path)
    return Case(_native.tpcap_parse(name, read_text(path, "case")))


def solve(case: Case, *, margin: float = 0.1, max_time_s: float = 10.0, plant: str = "realistic",
          seed: int = 0, smooth: bool = True, v_max: float = 2.5, a_max: float = 1.0,
          phi_max: float = 0.7, omega_max: float = 0.5, refine: bool = True) -> Solution:
    """Solves ``case`` as ``autopark tpcap`` does: hybrid A*, smoothing and timing under
    the limits (TPCAP's by default), the time-optimal refinement unless ``refine`` (or
    ``smooth``) is false, then the drive on ``plant`` with ``seed``."""
    if not isinstance(case, Case):
        raise TypeError(f"argument `case`: expected tpcap.Case, got {type(case).__name__}")
    text = _native.tpcap_solve(case._data, float(margin), float(max_time_s), plant, int(seed),
                               bool(smooth), float(v_max), float(a_max), float(phi_max),
                               float(omega_max), bool(refine))
    return Solution(case, json.loads(text))


def score(case: Case, solution: Union[Solution, str, "os.PathLike[str]", np.ndarray], *,
          v_max: float = 2.5, a_max: float = 1.0, phi_max: float = 0.7,
          omega_max: float = 0.5) -> Dict[str, Any]:
    """Scores a solution as TPCAP does (``autopark tpcap-score``): a :class:`Solution`,
    a ``solution.csv`` path, or an ``(N, 4)`` array of ``t, x, y, theta``. A bad row raises
    :class:`autopark.AutoparkError` naming its line and rule."""
    if not isinstance(case, Case):
        raise TypeError(f"argument `case`: expected tpcap.Case, got {type(case).__name__}")
    if isinstance(solution, Solution):
        text, name = solution.solution_csv, "solution"
    elif isinstance(solution, (str, os.PathLike)):
        text, name, _ = text_or_file(solution, "solution", (".csv",))
    else:
        a = np.asarray(solution, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 4:
            raise _native.AutoparkError(f"argument `solution`: shape {a.shape}: expected (N, 4) rows of t, x, y, theta")
        text = "t,x,y,theta\n" + "".join(f"{t!r},{x!r},{y!r},{th!r}\n" for t, x, y, th in a.tolist())
        name = "solution"
    return json.loads(_native.tpcap_score(case._data, text, name, float(v_max), float(a_max),
                                          float(phi_max), float(omega_max)))
