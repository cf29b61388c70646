#!/usr/bin/env python3
"""Cross-check of crates/reeds-shepp against rsplan, an independent Python
implementation of Reeds & Shepp (1990) that writes the 48 words out as 12 formulas
rather than deriving them by symmetry as we do.

Reads the CSV printed by `cargo run --release -p reeds_shepp --example rs_queries`,
solves every query with rsplan, and compares the shortest lengths. Where they differ,
it drives both paths to their ends to say which one misses the goal.

Usage (see docs/dev-reeds-shepp.md):
    python3 scripts/rs_crosscheck.py queries.csv [--tol 1e-6]
Exit status 0 when every query agrees within the relative tolerance, 1 otherwise.
"""
import argparse
import csv
import math
import sys

from rsplan import planner  # pip install rsplan numpy


def advance(pose, kappa, d):
    """Exact arc (or line) of signed length d and curvature kappa from pose."""
    x, y, th = pose
    dth = kappa * d
    half = 0.5 * dth
    sinc = 1.0 - half * half / 6.0 if abs(half) < 1e-8 else math.sin(half) / half
    chord = d * sinc
    return (x + chord * math.cos(th + half), y + chord * math.sin(th + half), th + dth)


def end_error(pose, goal):
    dth = (pose[2] - goal[2]) % (2.0 * math.pi)
    return math.hypot(pose[0] - goal[0], pose[1] - goal[1]) + min(dth, 2.0 * math.pi - dth)


def rsplan_shortest(start, goal, r):
    """rsplan's shortest candidate. We take the minimum of its candidate list ourselves:
    planner.path() prefers fewer segments within a length tolerance, and with a
    tolerance of 0 it still indexes a second candidate that may not exist."""
    paths = planner._solve_path(start, goal, r, step_size=10.0)
    best = min(paths, key=lambda p: p.total_length)
    pose = start
    for seg in best.segments:
        kappa = {"left": 1.0 / r, "right": -1.0 / r, "straight": 0.0}[seg.type]
        pose = advance(pose, kappa, seg.direction * abs(seg.length))
    word = "".join(
        seg.type[0].upper() + ("+" if seg.direction > 0 else "-")
        for seg in best.segments
        if abs(seg.length) > 1e-12
    )
    return best.total_length, word, end_error(pose, goal)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="output of the rs_queries example")
    ap.add_argument("--tol", type=float, default=1e-6, help="relative length tolerance")
    ap.add_argument(
        "--write-fixture",
        metavar="PATH",
        help="also write x0,y0,th0,x1,y1,th1,r,rsplan_length for the crate's test",
    )
    args = ap.parse_args()
    fixture = []

    n = 0
    worst = (0.0, None)
    bad = []
    with open(args.csv, newline="") as f:
        for row in csv.DictReader(f):
            start = (float(row["x0"]), float(row["y0"]), float(row["th0"]))
            goal = (float(row["x1"]), float(row["y1"]), float(row["th1"]))
            r = float(row["r"])
            ours = float(row["length"])
            theirs, word, their_err = rsplan_shortest(start, goal, r)
            fixture.append([row[k] for k in ("x0", "y0", "th0", "x1", "y1", "th1", "r")] + [repr(float(theirs))])
            rel = abs(ours - theirs) / max(theirs, 1e-12)
            n += 1
            if rel > worst[0]:
                worst = (rel, row)
            if rel > args.tol:
                bad.append((rel, row, theirs, word, their_err))

    if args.write_fixture:
        with open(args.write_fixture, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["x0", "y0", "th0", "x1", "y1", "th1", "r", "rsplan_length"])
            w.writerows(fixture)
    print(f"queries: {n}")
    print(f"max relative length difference: {worst[0]:.3e}")
    if worst[1] is not None:
        w = worst[1]
        print(f"  at start=({w['x0']}, {w['y0']}, {w['th0']}) goal=({w['x1']}, {w['y1']}, {w['th1']}) r={w['r']}")
    print(f"disagreements above {args.tol:g}: {len(bad)}")
    for rel, row, theirs, word, their_err in sorted(bad, key=lambda b: -b[0])[:20]:
        ours = float(row["length"])
        shorter = "ours" if ours < theirs else "rsplan"
        print(
            f"  rel {rel:.2e}: ours {ours:.9f} {row['word']} (end err {float(row['end_err']):.1e}), "
            f"rsplan {theirs:.9f} {word} (end err {their_err:.1e}); shorter: {shorter}"
        )
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
