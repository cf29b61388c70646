"""Runs a seeded batch of paper-lot variations at several occupancies (random start in
the aisle, each space taken with that probability) and plots the success rate against
the occupancy, with 95% Wilson intervals.

    python python/examples/occupancy_batch.py [--runs 50] [--engine local|ray] [--out ...]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import autopark as ap  # noqa: E402

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "paper-lot.toml"


def wilson(k: int, n: int, z: float = 1.96):
    """The 95% Wilson score interval of k successes in n."""
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return c - h, c + h


def main() -> None:
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--runs", type=int, default=50, help="runs per occupancy")
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--engine", default="local", choices=["local", "ray"])
    a.add_argument("--out", default="occupancy_batch.png")
    args = a.parse_args()

    sc = ap.Scenario.from_toml(SCENARIO)
    levels = [0.0, 0.25, 0.5, 0.75, 0.875]
    rates, lo, hi = [], [], []
    for occ in levels:
        r = ap.batch.run(sc, runs=args.runs, seed=args.seed, random_start=True,
                         random_occupancy=occ, engine=args.engine)
        a_, b_ = wilson(r.parked, r.runs)
        rates.append(r.success_rate)
        lo.append(r.success_rate - a_)
        hi.append(b_ - r.success_rate)
        print(f"occupancy {occ:.3f}: parked {r.parked}/{r.runs} ({100 * r.success_rate:.1f}%), {r.wall_s:.1f} s")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.errorbar(levels, [100 * x for x in rates], yerr=[[100 * x for x in lo], [100 * x for x in hi]],
                fmt="o-", capsize=4)
    ax.set_xlabel("occupancy (probability each space is taken)")
    ax.set_ylabel("parked, % of runs (95% Wilson interval)")
    ax.set_ylim(0, 105)
    ax.set_title(f"paper-lot, random start, {args.runs} runs per point, seed {args.seed}", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
