#!/usr/bin/env python3
"""Cross-check the paper-unoptimised two-stage controller against scikit-fuzzy.

Builds both stages from controllers/paper-unoptimised.fll (parsed here, so the
check is of the shipped file, not of a re-typed design), evaluates them with
scikit-fuzzy's own functions (trimf / trapmf membership, np.fmin implication,
np.fmax aggregation, skfuzzy.defuzz(..., 'centroid')) on the grid that
`cargo run -p autopark --example controller_grid` prints, and reports the
largest difference in % of each output's range.

Universe resolution (fixed): theta_e sampled every 0.01 deg on [-180, 180]
(36001 points), phi every 0.0025 deg on [-45, 45] (36001 points).

Usage:
  python3 -m venv /tmp/skf && /tmp/skf/bin/pip install scikit-fuzzy numpy scipy networkx
  cargo run -q -p autopark --example controller_grid > /tmp/grid.csv
  /tmp/skf/bin/python scripts/skfuzzy_check.py controllers/paper-unoptimised.fll /tmp/grid.csv
Exit status 1 if any difference exceeds 0.5 % of the output range.

If pyfuzzylite is installed too (`pip install pyfuzzylite`), the script also loads
the FLL file with fuzzylite's own FllImporter and compares fuzzylite's two-pass
evaluation (stage 1, copy theta_e into theta_e_in, stage 2) on the same grid.
"""
import csv
import sys
import time

import numpy as np
import skfuzzy as fuzz

STEP = {"theta_e": 0.01, "phi": 0.0025}
LIMIT_PERCENT = 0.5


def parse_fll(path):
    """The subset of FLL the file uses: variables, ranges, Triangle/Ramp terms, rules."""
    variables, blocks, cur = {}, {}, None
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if not line or ":" not in line:
                continue
            key, value = (s.strip() for s in line.split(":", 1))
            if key in ("InputVariable", "OutputVariable"):
                cur = variables.setdefault(value, {"terms": {}, "kind": key})
            elif key == "RuleBlock":
                cur = blocks.setdefault(value, {"rules": []})
            elif key == "range":
                cur["range"] = tuple(float(v) for v in value.split())
            elif key == "term":
                name, kind, *params = value.split()
                cur["terms"][name] = (kind, [float(p) for p in params])
            elif key == "rule":
                w = value.split()
                # if A is X and B is Y then Z is W
                assert w[0] == "if" and w[2] == "is" and w[4] == "and" and w[6] == "is" and w[8] == "then", value
                blocks_rule = ((w[1], w[3]), (w[5], w[7]), (w[9], w[11]))
                cur["rules"].append(blocks_rule)
            elif key in ("conjunction", "implication"):
                assert value == "Minimum", value
            elif key == "aggregation":
                assert value == "Maximum", value
            elif key == "defuzzifier":
                assert value.split()[0] == "Centroid", value
    return variables, blocks


def mf(kind, p, x):
    x = np.asarray(x, dtype=float)
    if kind == "Triangle":
        return fuzz.trimf(x, p)
    if kind == "Ramp":
        start, end = p
        if start < end:
            return np.clip((x - start) / (end - start), 0.0, 1.0)
        return np.clip((start - x) / (start - end), 0.0, 1.0)
    raise ValueError(kind)


class Stage:
    def __init__(self, variables, block):
        self.rules = block["rules"]
        (a, _), (b, _), (out, _) = self.rules[0]
        self.inputs = (a, b)
        self.out = out
        lo, hi = variables[out]["range"]
        n = int(round((hi - lo) / STEP[out])) + 1
        self.universe = np.linspace(lo, hi, n)
        self.out_mf = {t: mf(k, p, self.universe) for t, (k, p) in variables[out]["terms"].items()}
        self.in_terms = [variables[v]["terms"] for v in self.inputs]
        self.in_range = [variables[v]["range"] for v in self.inputs]
        self.range = (lo, hi)

    def __call__(self, x1, x2):
        xs = [min(max(x, r[0]), r[1]) for x, r in zip((x1, x2), self.in_range)]
        mu = [{t: float(mf(k, p, [x])[0]) for t, (k, p) in terms.items()} for x, terms in zip(xs, self.in_terms)]
        agg = np.zeros_like(self.universe)
        for (_, ta), (_, tb), (_, to) in self.rules:
            w = min(mu[0][ta], mu[1][tb])
            if w > 0.0:
                agg = np.fmax(agg, np.fmin(w, self.out_mf[to]))
        if agg.max() <= 0.0:
            return 0.0
        return float(fuzz.defuzz(self.universe, agg, "centroid"))


def fuzzylite_check(fll, grid):
    """Optional: the FLL file read by pyfuzzylite itself (True if absent)."""
    try:
        import fuzzylite as fl
    except ImportError:
        print("pyfuzzylite not installed: FLL import check skipped")
        return True
    with open(fll) as f:
        engine = fl.FllImporter().from_string(f.read())
    var = engine.input_variable
    worst = {1: 0.0, 2: 0.0}
    with open(grid) as f:
        for row in csv.DictReader(f):
            k, x1, x2, ours = int(row["stage"]), float(row["x1"]), float(row["x2"]), float(row["output"])
            if k == 1:
                values, out, rng = {"u1": x1, "u2": x2, "d_e": 10.0, "theta_e_in": 0.0}, "theta_e", 360.0
            else:
                values, out, rng = {"u1": 0.0, "u2": 0.0, "d_e": x1, "theta_e_in": x2}, "phi", 90.0
            for name, v in values.items():
                var(name).value = v
            engine.process()
            ref = float(np.asarray(engine.output_variable(out).value).reshape(-1)[0])
            worst[k] = max(worst[k], 100.0 * abs(ref - ours) / rng)
    print(f"pyfuzzylite {fl.__version__} loaded the FLL file ({len(engine.rule_blocks)} rule blocks, "
          f"{sum(len(b.rules) for b in engine.rule_blocks)} rules); max |autopark - fuzzylite| = "
          f"{worst[1]:.2e} % (stage 1), {worst[2]:.2e} % (stage 2) of range (fuzzylite samples the centroid at the file's Centroid N points)")
    return max(worst.values()) <= LIMIT_PERCENT


def main():
    fll, grid = sys.argv[1], sys.argv[2]
    variables, blocks = parse_fll(fll)
    stages = {1: Stage(variables, blocks["stage1"]), 2: Stage(variables, blocks["stage2"])}
    worst = {1: (0.0, None), 2: (0.0, None)}
    count = {1: 0, 2: 0}
    with open(grid) as f:
        for row in csv.DictReader(f):
            k = int(row["stage"])
            x1, x2, ours = float(row["x1"]), float(row["x2"]), float(row["output"])
            ref = stages[k](x1, x2)
            lo, hi = stages[k].range
            pct = 100.0 * abs(ref - ours) / (hi - lo)
            count[k] += 1
            if pct > worst[k][0]:
                worst[k] = (pct, (x1, x2, ours, ref))
    ok = True
    for k, name in ((1, "stage 1 theta_e"), (2, "stage 2 phi")):
        pct, at = worst[k]
        print(f"{name}: {count[k]} points, max |autopark - skfuzzy| = {pct:.3e} % of range"
              + (f" at x1={at[0]}, x2={at[1]} (ours {at[2]:.6f}, skfuzzy {at[3]:.6f})" if at else ""))
        ok &= pct <= LIMIT_PERCENT
    ok &= fuzzylite_check(fll, grid)
    # Time one two-stage evaluation in scikit-fuzzy (same functions as above).
    rng = np.random.default_rng(1)
    samples = [(rng.uniform(-180, 180), rng.uniform(-180, 180), rng.uniform(0, 30)) for _ in range(200)]
    t0 = time.perf_counter()
    for u1, u2, d in samples:
        stages[2](d, stages[1](u1, u2))
    per = (time.perf_counter() - t0) / len(samples)
    print(f"scikit-fuzzy two-stage evaluation: {per * 1e6:.1f} us per call (mean of {len(samples)}, universes of 36001 points)")
    print("PASS" if ok else "FAIL: difference above 0.5 % of the range")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
