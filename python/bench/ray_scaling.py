"""A Ray batch against `autopark batch`: the same rows, and the wall time with 1 and 2
Ray workers (local Ray, one CPU per task, so N workers run N tasks at once).

    python python/bench/ray_scaling.py --bin target/release/autopark [--runs 2000]

Prints the wall times and the speed-up, and exits 1 unless every row (plan_ms aside)
equals batch.csv.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import tempfile
import time
from pathlib import Path

import ray

import autopark as ap

ROOT = Path(__file__).resolve().parents[2]
ARGS = dict(random_start=True, random_occupancy=0.5, events_rate=0.3,
            noise={"pose_m": 0.02, "heading_deg": 0.5})
CLI = ["--random-start", "--random-occupancy", "0.5", "--events-rate", "0.3",
       "--noise", "pose_m=0.02,heading_deg=0.5"]


def drop_plan_ms(rows):
    i = rows[0].index("plan_ms")
    return [r[:i] + r[i + 1:] for r in rows]


def main() -> None:
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--bin", help="the autopark binary; without it the rows are not compared")
    a.add_argument("--runs", type=int, default=2000)
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--chunk-size", type=int, default=None,
                   help="runs per Ray task (default: the library's, about four tasks per CPU)")
    a.add_argument("--workers", default="1,2", help="worker counts to time, comma-separated")
    a.add_argument("--plant", default=None,
                   help="the car (`ideal` or `realistic`; default: the scenario's, the realistic car)")
    args = a.parse_args()
    scenario = ROOT / "scenarios" / "paper-lot.toml"
    sc = ap.Scenario.from_toml(scenario)

    cli_rows, t_cli = None, None
    if args.bin:
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            plant = ["--plant", args.plant] if args.plant else []
            subprocess.run([args.bin, "batch", str(scenario), "--runs", str(args.runs), "--seed",
                            str(args.seed), *CLI, *plant, "--out", out], check=True,
                           capture_output=True)
            t_cli = time.perf_counter() - t0
            with open(Path(out) / "batch.csv", newline="") as f:
                cli_rows = list(csv.reader(f))

    times = {}
    same = True
    for workers in [int(w) for w in args.workers.split(",")]:
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        try:
            r = ap.batch.run(sc, runs=args.runs, seed=args.seed, **ARGS, plant=args.plant,
                             engine="ray", chunk_size=args.chunk_size)
        finally:
            ray.shutdown()
        times[workers] = r.wall_s
        ok = cli_rows is None or drop_plan_ms(r.csv_rows()) == drop_plan_ms(cli_rows)
        same &= ok
        print(f"ray, {workers} worker(s): {args.runs} runs in {r.wall_s:.1f} s "
              f"({args.runs / r.wall_s:.1f} runs/s), rows identical to autopark batch: {ok if cli_rows else 'not compared'}")
    if t_cli is not None:
        print(f"autopark batch (2 threads): {t_cli:.1f} s ({args.runs / t_cli:.1f} runs/s)")
    if 1 in times and 2 in times:
        print(f"speed-up 1 -> 2 Ray workers: {times[1] / times[2]:.2f}x")
    raise SystemExit(0 if same else 1)


if __name__ == "__main__":
    main()
