"""autopark's fuzzy engine against pyfuzzylite and scikit-fuzzy on the shipped FLL
(controllers/paper-unoptimised.fll): agreement at random points, and throughput.

Run in a throwaway virtual environment (not part of the test suite: it needs two more
packages from PyPI):

    python3 -m venv /tmp/fz && /tmp/fz/bin/pip install ./python pyfuzzylite scikit-fuzzy
    /tmp/fz/bin/python python/bench/fuzzy_vs_pyfuzzylite.py [--points 100000] [--check 200]

One evaluation is one inference of the whole engine: the four inputs u1, u2, d_e,
theta_e_in in, both outputs theta_e (rule block stage1) and phi (stage2) out. The
scikit-fuzzy engine is built here from the same FLL (the same triangles, the ramp as a
trapezoid, the same rules, min/max, centroid).
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

import numpy as np

import autopark as ap

FLL = Path(__file__).resolve().parents[2] / "controllers" / "paper-unoptimised.fll"
RANGES = {"u1": (-180, 180), "u2": (-180, 180), "d_e": (0, 30), "theta_e_in": (-180, 180)}


def points(n: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    return {k: rng.uniform(a, b, n) for k, (a, b) in RANGES.items()}


def pyfuzzylite_engine(text: str):
    import fuzzylite as fl

    return fl.FllImporter().from_string(text)


def pyfuzzylite_eval(engine, pts: dict, i: int) -> tuple:
    for k, v in pts.items():
        engine.input_variable(k).value = float(v[i])
    engine.process()
    return float(np.ravel(engine.output_variable("theta_e").value)[0]), float(np.ravel(engine.output_variable("phi").value)[0])


def skfuzzy_system(text: str):
    """The FLL's variables, terms and rules as a scikit-fuzzy control system."""
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    variables, current = {}, None
    for line in text.splitlines():
        m = re.match(r"(InputVariable|OutputVariable): (\w+)", line)
        if m:
            current = m.group(2)
            variables[current] = {"kind": m.group(1), "terms": {}}
            continue
        m = re.match(r"\s+range: (\S+) (\S+)", line)
        if m and current:
            variables[current]["range"] = (float(m.group(1)), float(m.group(2)))
        m = re.match(r"\s+term: (\w+) (Triangle|Ramp) (.*)", line)
        if m and current:
            variables[current]["terms"][m.group(1)] = (m.group(2), [float(x) for x in m.group(3).split()])
        if line.startswith("RuleBlock"):
            current = None
    objs = {}
    for name, v in variables.items():
        lo, hi = v["range"]
        universe = np.linspace(lo, hi, 1001)
        obj = (ctrl.Antecedent if v["kind"] == "InputVariable" else ctrl.Consequent)(universe, name)
        if v["kind"] == "OutputVariable":
            obj.defuzzify_method = "centroid"
        for t, (shape, p) in v["terms"].items():
            if shape == "Triangle":
                obj[t] = fuzz.trimf(universe, p)
            else:
                a, b = p
                obj[t] = fuzz.trapmf(universe, [a, b, hi + 1, hi + 2])
        objs[name] = obj
    rules = []
    for m in re.finditer(r"rule: if (\w+) is (\w+) and (\w+) is (\w+) then (\w+) is (\w+)", text):
        a, ta, b, tb, c, tc = m.groups()
        rules.append(ctrl.Rule(objs[a][ta] & objs[b][tb], objs[c][tc]))
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


def main() -> None:
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--points", type=int, default=100_000)
    a.add_argument("--check", type=int, default=200)
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--coarse", type=int, default=1000,
                   help="also time and compare pyfuzzylite at this `Centroid N` (the FLL says 10000)")
    args = a.parse_args()
    text = FLL.read_text()
    engine = ap.fuzzy.Engine.from_fll(FLL)
    ranges = {n: hi - lo for n, lo, hi in engine.outputs}
    pts = points(args.points, args.seed)

    t0, c0 = time.perf_counter(), time.process_time()
    mine = engine.evaluate(**pts)
    t_mine, c_mine = time.perf_counter() - t0, time.process_time() - c0

    rng = np.random.default_rng(args.seed + 1)
    idx = rng.choice(args.points, size=args.check, replace=False)

    def compare(fl_text: str):
        fle = pyfuzzylite_engine(fl_text)
        worst = {n: 0.0 for n in ranges}
        c0 = time.process_time()
        for i in idx:
            te, phi = pyfuzzylite_eval(fle, pts, int(i))
            for n, v in (("theta_e", te), ("phi", phi)):
                worst[n] = max(worst[n], abs(mine[n][i] - v) / ranges[n])
        return worst, (time.process_time() - c0) / args.check

    # pyfuzzylite integrates the centroid by the midpoint rule over `Centroid N` samples;
    # autopark's centroid of a piecewise-linear aggregate is exact, so its N is unused. The
    # shipped FLL says N = 10000 (`control::rules::EXPORTED_RESOLUTION`), at which
    # pyfuzzylite's O(1/N^2) integration error is under 1e-6 of the range; at the coarser N
    # it is about a hundred times larger, and pyfuzzylite about ten times faster, so the
    # throughput ratio is given at both, and the headline at the coarse (faster) one.
    own = re.search(r"Centroid (\d+)", text)
    own_n = int(own.group(1)) if own else 0
    worst, t_fl_own = compare(text)
    text_coarse = re.sub(r"Centroid (\d+)", f"Centroid {args.coarse}", text)
    worst_coarse, t_fl = compare(text_coarse)

    sk = skfuzzy_system(text)
    n_sk = min(args.check, 50)
    c0 = time.process_time()
    for i in idx[:n_sk]:
        for k, v in pts.items():
            sk.input[k] = float(v[i])
        sk.compute()
    t_sk = (time.process_time() - c0) / n_sk

    # CPU time (all threads of the process), so that the ratios hold on a loaded machine.
    per_mine = c_mine / args.points
    print(f"autopark     {args.points} points in {t_mine:.3f} s wall, {c_mine:.3f} s CPU: "
          f"{per_mine * 1e6:.3f} us CPU per evaluation (input copies and all)")
    print(f"pyfuzzylite  {args.check} points at the FLL's own Centroid {own_n}: "
          f"{t_fl_own * 1e3:.3f} ms CPU per evaluation; worst |difference| / output range: "
          f"theta_e {worst['theta_e']:.2e}, phi {worst['phi']:.2e}")
    print(f"pyfuzzylite  {args.check} points at Centroid {args.coarse}: {t_fl * 1e3:.3f} ms CPU per "
          f"evaluation; worst |difference| / output range: theta_e {worst_coarse['theta_e']:.2e}, "
          f"phi {worst_coarse['phi']:.2e}")
    print(f"scikit-fuzzy {n_sk} points: {t_sk * 1e3:.3f} ms CPU per evaluation")
    print(f"ratio        pyfuzzylite (Centroid {args.coarse}) / autopark {t_fl / per_mine:,.0f}x; "
          f"pyfuzzylite (Centroid {own_n}) / autopark {t_fl_own / per_mine:,.0f}x; "
          f"scikit-fuzzy / autopark {t_sk / per_mine:,.0f}x")
    ok = all(w <= 1e-6 for w in worst.values())
    print("agreement    " + ("within 1e-6 of the output range" if ok else "NOT within 1e-6 of the output range"))
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()
