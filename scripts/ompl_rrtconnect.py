#!/usr/bin/env python3
"""OMPL's RRTConnect against our hybrid A* on one scenario, in one session.

OMPL plans in its Reeds-Shepp state space (turning radius 1/kappa_max of the scenario's
car, bounds = the drivable area's box) and asks OUR collision test, the exact footprint
slack of `World::slack`, through the `collision_ffi` cdylib and ctypes. Then the
script runs the criterion bench of our hybrid A* on the same scenario and prints the
ratio of the medians. See scripts/README-ompl.md for how to run it and what it shows.

OMPL is not a project dependency: use a throwaway venv
(python3 -m venv /tmp/ompl-venv && /tmp/ompl-venv/bin/pip install ompl).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
CONTACT_TOLERANCE_M = 1e-4  # geometry::swept::CONTACT_TOLERANCE_M
AUDIT_STEP_M = 0.01


def load_library(path: Path) -> ctypes.CDLL:
    """Loads the cdylib and declares the signatures of its functions."""
    lib = ctypes.CDLL(str(path))
    vp, d, cp = ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p
    dp = ctypes.POINTER(ctypes.c_double)
    sigs = {
        "autopark_world_load": (vp, [cp]),
        "autopark_world_free": (None, [vp]),
        "autopark_pose_free": (ctypes.c_int, [vp, d, d, d]),
        "autopark_pose_slack": (d, [vp, d, d, d]),
        "autopark_count_free": (ctypes.c_int64, [vp, dp, ctypes.c_size_t]),
        "autopark_start_pose": (ctypes.c_int, [vp, dp]),
        "autopark_goal_pose": (ctypes.c_int, [vp, cp, dp]),
        "autopark_kappa_max": (d, [vp]),
        "autopark_drivable_bounds": (ctypes.c_int, [vp, dp]),
        "autopark_hybrid_astar": (ctypes.c_int, [vp, cp, dp]),
        "autopark_last_error": (ctypes.c_size_t, [ctypes.c_char_p, ctypes.c_size_t]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype = res
        f.argtypes = args
    return lib


def last_error(lib: ctypes.CDLL) -> str:
    n = lib.autopark_last_error(None, 0)
    buf = ctypes.create_string_buffer(n + 1)
    lib.autopark_last_error(buf, n + 1)
    return buf.value.decode("utf-8", "replace")


def doubles(n: int):
    return (ctypes.c_double * n)()


def percentile(xs: list[float], q: float) -> float:
    """Linear-interpolation percentile (numpy's default), q in [0, 100]."""
    s = sorted(xs)
    if not s:
        return math.nan
    k = (len(s) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def gear_runs(poses: list[tuple[float, float, float]]) -> int:
    """Number of maximal runs of one gear along densely sampled poses (our
    `Path::gear_changes` count): the sign of the motion along the heading."""
    runs, last = 0, 0
    for (x0, y0, t0), (x1, y1, _) in zip(poses, poses[1:]):
        along = (x1 - x0) * math.cos(t0) + (y1 - y0) * math.sin(t0)
        if abs(along) < 1e-9:
            continue
        sign = 1 if along > 0 else -1
        if sign != last:
            runs += 1
            last = sign
    return runs


def parse_criterion(text: str, name: str) -> dict | None:
    """The `time: [low mid high]` line criterion prints after the bench `name`."""
    units = {"ns": 1e-6, "µs": 1e-3, "us": 1e-3, "ms": 1.0, "s": 1e3}
    idx = text.find(name)
    if idx < 0:
        return None
    m = re.search(
        r"time:\s+\[([\d.]+)\s*(\S+)\s+([\d.]+)\s*(\S+)\s+([\d.]+)\s*(\S+)\]", text[idx:]
    )
    if not m:
        return None
    v = [float(m.group(i)) * units.get(m.group(i + 1), math.nan) for i in (1, 3, 5)]
    return {"low_ms": v[0], "median_ms": v[1], "high_ms": v[2]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=str(REPO / "scenarios/paper-single-space.toml"))
    ap.add_argument("--space", default="S2")
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=5.0, help="seconds per OMPL run")
    ap.add_argument(
        "--resolution-m",
        type=float,
        default=0.1,
        help="OMPL motion-check step along the Reeds-Shepp curve, metres",
    )
    ap.add_argument(
        "--motion-validator",
        choices=["discrete", "reeds-shepp"],
        default="discrete",
        help="OMPL's default DiscreteMotionValidator, or ReedsSheppMotionValidator",
    )
    ap.add_argument("--no-build", action="store_true", help="use the built cdylib as is")
    ap.add_argument("--no-bench", action="store_true", help="skip the cargo bench")
    ap.add_argument("--json", help="also write the figures to this file")
    args = ap.parse_args()

    from ompl import base as ob, geometric as og, util as ou

    ou.setLogLevel(ou.LOG_WARN)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not args.no_build:
        cmd = ["cargo", "build", "--release", "-p", "autopark", "--example", "collision_ffi"]
        subprocess.run(cmd, cwd=REPO, check=True)
    lib = load_library(target / "release/examples/libcollision_ffi.so")
    h = lib.autopark_world_load(args.scenario.encode())
    if not h:
        print(f"cannot load {args.scenario}: {last_error(lib)}", file=sys.stderr)
        return 1
    start, goal, box = doubles(3), doubles(3), doubles(4)
    if (
        lib.autopark_start_pose(h, start) != 1
        or lib.autopark_goal_pose(h, args.space.encode(), goal) != 1
        or lib.autopark_drivable_bounds(h, box) != 1
    ):
        print(last_error(lib), file=sys.stderr)
        return 1
    kappa = lib.autopark_kappa_max(h)
    radius = 1.0 / kappa

    space = ob.ReedsSheppStateSpace(radius)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, box[0])
    bounds.setLow(1, box[1])
    bounds.setHigh(0, box[2])
    bounds.setHigh(1, box[3])
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    calls = [0]
    pose_free = lib.autopark_pose_free

    def is_valid(s) -> bool:
        calls[0] += 1
        return pose_free(h, s.getX(), s.getY(), s.getYaw()) == 1

    si.setStateValidityChecker(is_valid)
    extent = space.getMaximumExtent()
    si.setStateValidityCheckingResolution(args.resolution_m / extent)
    if args.motion_validator == "reeds-shepp":
        si.setMotionValidator(ob.ReedsSheppMotionValidator(si))
    si.setup()
    step_m = space.getLongestValidSegmentLength()

    def state(p) -> object:
        s = space.allocState()
        s.setX(p[0])
        s.setY(p[1])
        s.setYaw(p[2])
        return s

    s_start, s_goal = state(start), state(goal)
    print(f"scenario {args.scenario}, space {args.space}")
    print(f"start {list(start)}, goal {list(goal)}, turning radius {radius:.4f} m")
    print(f"bounds x [{box[0]}, {box[2]}], y [{box[1]}, {box[3]}]; extent {extent:.3f}")
    print(f"motion-check step {step_m:.4f} m (fraction {args.resolution_m / extent:.5f})")
    for which, p in (("start", start), ("goal", goal)):
        print(f"{which} slack {lib.autopark_pose_slack(h, *p):.4f} m")
    if Path(args.scenario).resolve() == (REPO / "scenarios/paper-single-space.toml").resolve():
        # By hand for the Camry (width 1.82 m, rear overhang 1.10 m, 4.825 m long): at the
        # start (y 4.2) its side is 4.2 - 0.91 - 2.5 = 0.79 m above the car parked in S3,
        # less the 0.1 m margin; on the goal (y 1.41) its side is 1.41 - 0.91 = 0.50 m
        # from the kerb (y 0), less 0.3 m, while both parked cars are 0.8375 m away.
        # A pose in the middle of S1 overlaps the car parked there.
        for what, got, want in (
            ("start slack", lib.autopark_pose_slack(h, *start), 0.69),
            ("goal slack", lib.autopark_pose_slack(h, *goal), 0.20),
            ("pose in S1 free", lib.autopark_pose_free(h, 2.0, 1.25, 0.0), 0),
        ):
            if abs(got - want) > 1e-9:
                print(f"{what} is {got}, by hand {want}", file=sys.stderr)
                return 1

    def solve_once(seed: int, checker=None):
        """One seeded RRTConnect query from a fresh planner; returns (exact, seconds, checks, setup)."""
        # After the first query OMPL logs that reseeding "will not lead to deterministic
        # sampling"; it does here, since every query builds fresh planner and sampler
        # RNGs from the seed generator, and the run checks it (seeding_reproducible).
        # So that one message is silenced.
        ou.noOutputHandler()
        ou.RNG.setSeed(seed)
        ou.restorePreviousOutputHandler()
        ss = og.SimpleSetup(si)
        if checker is not None:
            ss.setStateValidityChecker(checker)
        ss.setStartAndGoalStates(s_start, s_goal)
        ss.setPlanner(og.RRTConnect(si))
        ss.setup()
        calls[0] = 0
        t0 = time.perf_counter()
        ss.solve(args.time_limit)
        dt = time.perf_counter() - t0
        exact = ss.haveExactSolutionPath()
        return exact, dt, calls[0], ss

    # --- timed runs: the Python callback is part of OMPL's time here --------------
    runs = []
    for i in range(args.runs):
        seed = args.first_seed + i
        exact, dt, n, ss = solve_once(seed)
        rec = {"seed": seed, "exact": exact, "time_s": dt, "checks": n}
        if exact:
            path = ss.getSolutionPath()
            rec["length_m"] = path.length()
            dense = og.PathGeometric(path)
            dense.interpolate(max(2, math.ceil(path.length() / AUDIT_STEP_M) + 1))
            poses = [(s.getX(), s.getY(), s.getYaw()) for s in dense.getStates()]
            rec["audit_min_slack_m"] = min(lib.autopark_pose_slack(h, *p) for p in poses)
            rec["gear_runs"] = gear_runs(poses)
            t1 = time.perf_counter()
            ss.simplifySolution()
            rec["simplify_s"] = time.perf_counter() - t1
            rec["simplified_length_m"] = ss.getSolutionPath().length()
        runs.append(rec)
        print(
            f"seed {seed:3}: {'ok ' if exact else 'FAIL'} {dt * 1e3:8.1f} ms, "
            f"{n:6} checks, length {rec.get('length_m', math.nan):6.2f} m, "
            f"dense-audit slack {rec.get('audit_min_slack_m', math.nan):+.3f} m"
        )

    # Seeding check: the first seed again must give the same query.
    exact, dt, n, ss = solve_once(args.first_seed)
    reproducible = n == runs[0]["checks"] and exact == runs[0]["exact"]

    # --- callback cost, three ways ---------------------------------------------------
    # (1) the same seeds again with the time inside the callback summed (the timer adds
    #     its own cost, so this slightly overstates the share).
    inside = [0.0]
    perf = time.perf_counter

    def timed_valid(s) -> bool:
        t = perf()
        calls[0] += 1
        ok = pose_free(h, s.getX(), s.getY(), s.getYaw()) == 1
        inside[0] += perf() - t
        return ok

    inst_solve, inst_inside = 0.0, 0.0
    n_inst = min(args.runs, 20)
    for i in range(n_inst):
        inside[0] = 0.0
        _, dt, _, _ = solve_once(args.first_seed + i, timed_valid)
        inst_solve += dt
        inst_inside += inside[0]
    si.setStateValidityChecker(is_valid)
    # (2) per check: through OMPL's C++ isValid into the Python callback, against a C++
    #     call that needs no callback (satisfiesBounds), on uniform random states; and
    #     (3) the Rust check alone: the same poses in one autopark_count_free call.
    sampler = space.allocDefaultStateSampler()
    ou.noOutputHandler()
    ou.RNG.setSeed(12345)
    ou.restorePreviousOutputHandler()
    m = 20000
    samples = []
    for _ in range(m):
        s = space.allocState()
        sampler.sampleUniform(s)
        samples.append(s)
    t = perf()
    for s in samples:
        si.isValid(s)
    t_isvalid = (perf() - t) / m
    t = perf()
    for s in samples:
        si.satisfiesBounds(s)
    t_bounds = (perf() - t) / m
    # OMPL's own Reeds-Shepp distance (its nearest-neighbour queries call it), with
    # the same Python-to-C++ call overhead taken off.
    t = perf()
    for a, b in zip(samples, samples[1:]):
        si.distance(a, b)
    t_distance = max((perf() - t) / (m - 1) - t_bounds, 0.0)
    flat = doubles(3 * m)
    for k, s in enumerate(samples):
        flat[3 * k], flat[3 * k + 1], flat[3 * k + 2] = s.getX(), s.getY(), s.getYaw()
    reps = 5
    t = perf()
    for _ in range(reps):
        n_free = lib.autopark_count_free(h, flat, m)
    t_rust = (perf() - t) / (reps * m)
    one_by_one = sum(lib.autopark_pose_free(h, s.getX(), s.getY(), s.getYaw()) for s in samples)
    if one_by_one != n_free:
        print(f"batch check {n_free} free, one by one {one_by_one}", file=sys.stderr)
        return 1
    per_check_callback = max(t_isvalid - t_bounds, 0.0)

    # --- our hybrid A* on the same world, through the same library -------------------
    ha = doubles(3)
    ha_ok = lib.autopark_hybrid_astar(h, args.space.encode(), ha)
    ours = {"planned": ha_ok == 1}
    if ha_ok == 1:
        ours.update(length_m=ha[0], one_shot_ms=ha[1], gear_runs=int(ha[2]))
    else:
        ours["error"] = last_error(lib)
    bench = None
    if not args.no_bench:
        cmd = ["cargo", "bench", "-p", "autopark", "--bench", "hybrid_astar", "--", "paper-single-space"]
        out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
        bench = parse_criterion(out.stdout, "hybrid A*/paper-single-space")
        if bench is None:
            print(out.stdout[-2000:], out.stderr[-2000:], file=sys.stderr)
    lib.autopark_world_free(h)

    # --- summary ------------------------------------------------------------------------
    ok = [r for r in runs if r["exact"]]
    times_ms = [r["time_s"] * 1e3 for r in ok]
    checks = [r["checks"] for r in ok]
    total_s = sum(r["time_s"] for r in runs)
    total_checks = sum(r["checks"] for r in runs)
    summary = {
        "runs": len(runs),
        "success": len(ok),
        "time_limit_s": args.time_limit,
        "motion_check_step_m": step_m,
        "motion_validator": args.motion_validator,
        "turning_radius_m": radius,
        "ompl_median_ms": statistics.median(times_ms) if ok else math.nan,
        "ompl_mean_ms": statistics.fmean(times_ms) if ok else math.nan,
        "ompl_p90_ms": percentile(times_ms, 90),
        "ompl_min_ms": min(times_ms, default=math.nan),
        "ompl_max_ms": max(times_ms, default=math.nan),
        "ompl_median_checks": statistics.median(checks) if ok else math.nan,
        "ompl_mean_length_m": statistics.fmean(r["length_m"] for r in ok) if ok else math.nan,
        "ompl_median_length_m": statistics.median(r["length_m"] for r in ok) if ok else math.nan,
        "ompl_mean_simplified_length_m": (
            statistics.fmean(r["simplified_length_m"] for r in ok) if ok else math.nan
        ),
        "ompl_mean_simplify_ms": (
            statistics.fmean(r["simplify_s"] for r in ok) * 1e3 if ok else math.nan
        ),
        "ompl_median_gear_runs": statistics.median(r["gear_runs"] for r in ok) if ok else math.nan,
        "ompl_paths_breaking_margin_in_dense_audit": sum(
            1 for r in ok if r["audit_min_slack_m"] < CONTACT_TOLERANCE_M
        ),
        "ompl_worst_audit_slack_m": min((r["audit_min_slack_m"] for r in ok), default=math.nan),
        "seeding_reproducible": reproducible,
        "callback_share_instrumented": inst_inside / inst_solve if inst_solve > 0 else math.nan,
        "per_check_callback_us": per_check_callback * 1e6,
        "per_check_isvalid_us": t_isvalid * 1e6,
        "per_check_rust_us": t_rust * 1e6,
        "per_rs_distance_us": t_distance * 1e6,
        "random_states_free_fraction": n_free / m,
        "callback_share_estimated": (
            total_checks * per_check_callback / total_s if total_s > 0 else math.nan
        ),
        "hybrid_astar": ours,
        "hybrid_astar_bench": bench,
    }
    # OMPL's time with the callback replaced by the bare Rust check (an estimate).
    med_checks = summary["ompl_median_checks"]
    summary["ompl_median_ms_native_checker_est"] = summary["ompl_median_ms"] - med_checks * (
        per_check_callback - t_rust
    ) * 1e3
    if bench:
        summary["ratio_median"] = summary["ompl_median_ms"] / bench["median_ms"]
        summary["ratio_median_native_checker_est"] = (
            summary["ompl_median_ms_native_checker_est"] / bench["median_ms"]
        )

    print()
    print(json.dumps(summary, indent=2, sort_keys=True))
    if args.json:
        Path(args.json).write_text(json.dumps({"summary": summary, "runs": runs}, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
