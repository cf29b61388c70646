"""Batches of seeded random variations of one scenario, as ``autopark batch`` runs them,
on this machine (``engine="local"``) or as Ray tasks (``engine="ray"``).

Run ``i`` of a batch depends only on the batch seed and ``i``, so a batch split into
chunks of run indices gives the same rows whatever the chunks and wherever they run.
Ray is imported only when ``engine="ray"`` is asked for (``pip install ./python[ray]``).
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _native
from .results import _check_scenario, _float, _seed, controller_text
from .scenario import Scenario

#: Most runs one batch takes (the library's ``sim::batch::MAX_RUNS``).
MAX_RUNS = 10_000_000

#: ``batch.csv``'s columns, in its order.
COLUMNS = ("seed", "outcome", "reason", "space", "replans", "gear_changes", "length_m",
           "collisions", "guard_stops", "touching_motions", "rest_caps", "final_error_m",
           "final_error_deg", "plan_ms")

#: How ``batch.csv`` prints each float column (Rust's ``{:.N}``).
CSV_DECIMALS = {"length_m": 3, "final_error_m": 4, "final_error_deg": 3, "plan_ms": 1}


class BatchResult:
    """The rows of a batch, in run order: :attr:`rows` (dicts with ``batch.csv``'s
    fields; NaN where the run never finished a drive) and :attr:`columns` (one NumPy
    array per field). ``plan_ms`` is planning wall time, the one field that is not
    reproducible."""

    def __init__(self, rows: List[Dict[str, Any]], wall_s: float) -> None:
        for r in rows:
            for k in ("final_error_m", "final_error_deg"):
                if r[k] is None:
                    r[k] = math.nan
        self.rows = rows
        self.wall_s = wall_s
        self.columns: Dict[str, np.ndarray] = {}
        for c in COLUMNS:
            vals = [r[c] for r in rows]
            if c in ("outcome", "reason", "space"):
                self.columns[c] = np.array(vals, dtype=str)
            elif c == "seed":
                self.columns[c] = np.array(vals, dtype=np.uint64)
            elif c in CSV_DECIMALS:
                self.columns[c] = np.array(vals, dtype=np.float64)
            else:
                self.columns[c] = np.array(vals, dtype=np.int64)

    @property
    def runs(self) -> int:
        """Runs done."""
        return len(self.rows)

    @property
    def parked(self) -> int:
        """Runs that parked."""
        return int(np.sum(self.columns["outcome"] == "parked")) if self.rows else 0

    @property
    def success_rate(self) -> float:
        """Share of runs that parked."""
        return self.parked / self.runs if self.rows else math.nan

    def csv_rows(self) -> List[List[str]]:
        """The rows as ``batch.csv`` prints them (header first)."""
        out = [list(COLUMNS)]
        for r in self.rows:
            line = []
            for c in COLUMNS:
                v = r[c]
                if c in CSV_DECIMALS:
                    line.append("NaN" if math.isnan(v) else f"{v:.{CSV_DECIMALS[c]}f}")
                else:
                    line.append(str(v))
            out.append(line)
        return out

    def __repr__(self) -> str:
        return f"BatchResult(runs={self.runs}, parked={self.parked}, wall_s={self.wall_s:.1f})"


def _args(scenario: Scenario, runs: int, seed: int, noise: Optional[Mapping[str, float]],
          random_start: bool, random_occupancy: Optional[float], events_rate: float,
          cache: str, plant: Optional[str], guard: bool, law: str,
          curvature_reserve: Optional[float], controller: Any) -> Dict[str, Any]:
    _check_scenario(scenario)
    if isinstance(runs, bool) or not isinstance(runs, (int, np.integer)):
        raise TypeError(f"argument `runs`: expected an int, got {type(runs).__name__}")
    if not 1 <= int(runs) <= MAX_RUNS:
        raise _native.AutoparkError(
            f"argument `runs` = {runs}: must lie in [1, {MAX_RUNS}] (about three days of runs on two cores)")
    items: Dict[str, float] = {}
    if noise is not None:
        if not isinstance(noise, Mapping):
            raise TypeError(f"argument `noise`: expected a dict, got {type(noise).__name__}")
        items = {str(k): _float(f"noise[{k!r}]", v) for k, v in noise.items()}  # type: ignore[misc]
    fll, name = controller_text(controller, scenario)
    return dict(runs=int(runs), seed=_seed(seed) or 0, noise_items=items,
                random_start=bool(random_start),
                random_occupancy=_float("random_occupancy", random_occupancy),
                events_rate=_float("events_rate", events_rate), cache=str(cache),
                plant=plant, guard=bool(guard), law=str(law),
                curvature_reserve=_float("curvature_reserve", curvature_reserve),
                controller_fll=fll, controller_name=name)


def _chunk(scenario: Scenario, args: Dict[str, Any], start: int, end: int,
           threads: Optional[int]) -> List[Dict[str, Any]]:
    """Runs ``start..end`` of the batch (what one Ray task does)."""
    return json.loads(_native.batch_rows(scenario, start=start, end=end, threads=threads, **args))


def chunks(runs: int, chunk_size: int) -> List[Tuple[int, int]]:
    """The ``(start, end)`` index ranges of ``runs`` split into ``chunk_size`` runs."""
    return [(s, min(s + chunk_size, runs)) for s in range(0, runs, chunk_size)]


def run(scenario: Scenario, runs: int, seed: int = 0, *, noise: Optional[Mapping[str, float]] = None,
        random_start: bool = False, random_occupancy: Optional[float] = None,
        events_rate: float = 0.0, cache: str = "neighbours", plant: Optional[str] = None,
        guard: bool = True, law: str = "fuzzy-ff", curvature_reserve: Optional[float] = None,
        controller: Any = None, time_limit_s: Optional[float] = None, engine: str = "local",
        chunk_size: Optional[int] = None, address: Optional[str] = None,
        threads_per_task: int = 1) -> BatchResult:
    """Runs ``runs`` seeded variations of ``scenario``; the arguments are those of
    ``autopark batch`` (``noise`` as a dict: ``pose_m``, ``heading_deg``, ``steer_deg``,
    ``steer_rate_deg_s``) and the rows equal its ``batch.csv`` (``plan_ms`` aside).

    ``engine="local"`` runs them here on every core. ``engine="ray"`` splits them into
    chunks of ``chunk_size`` consecutive runs (default: about four chunks per CPU of the
    cluster), each a Ray task of ``threads_per_task`` CPUs, and gathers the rows in run
    order; it connects to ``address`` (``"auto"`` or ``"ray://host:10001"``), else to the
    running Ray, else starts a local one. ``time_limit_s`` is for the local engine only.
    """
    args = _args(scenario, runs, seed, noise, random_start, random_occupancy, events_rate,
                 cache, plant, guard, law, curvature_reserve, controller)
    import time

    t0 = time.perf_counter()
    if engine == "local":
        text = _native.batch_rows(scenario, time_limit_s=_float("time_limit_s", time_limit_s), **args)
        return BatchResult(json.loads(text), time.perf_counter() - t0)
    if engine != "ray":
        raise _native.AutoparkError(f"argument `engine` = {engine!r}: expected 'local' or 'ray'")
    if time_limit_s is not None:
        raise _native.AutoparkError("argument `time_limit_s`: the Ray engine runs every run (give it to engine='local')")
    if isinstance(threads_per_task, bool) or not isinstance(threads_per_task, int) or threads_per_task < 1:
        raise _native.AutoparkError(f"argument `threads_per_task` = {threads_per_task!r}: must be an int >= 1")
    rows = _run_ray(scenario, args, chunk_size, address, threads_per_task)
    return BatchResult(rows, time.perf_counter() - t0)


def _run_ray(scenario: Scenario, args: Dict[str, Any], chunk_size: Optional[int],
             address: Optional[str], threads: int) -> List[Dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise _native.AutoparkError(
            "engine='ray' needs Ray: pip install 'autopark[ray]' (or ./python[ray])") from None
    if not ray.is_initialized():
        ray.init(address=address) if address else ray.init()
    runs = args["runs"]
    if chunk_size is None:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        chunk_size = max(1, math.ceil(runs / (4 * cpus)))
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise _native.AutoparkError(f"argument `chunk_size` = {chunk_size!r}: must be an int >= 1")
    task = ray.remote(num_cpus=threads)(_chunk)
    sc = ray.put(scenario)
    refs = [task.remote(sc, args, s, e, threads) for s, e in chunks(runs, chunk_size)]
    out: List[Dict[str, Any]] = []
    for part in ray.get(refs):
        out.extend(part)
    return out
