#!/usr/bin/env python3
"""Independent cross-check of the structural analysis in crates/petri.

For every PNML file in DIR this script computes, with its own PNML reader, its own
firing rule and other algorithms than the Rust code:

  * P- and T-invariants: the extreme rays of the cones {y >= 0, y^T W = 0} and
    {x >= 0, W x = 0} by cddlib's double description method (pycddlib), scaled to
    integers with gcd 1 and checked exactly. Minimal-support semiflows are exactly
    the extreme rays of a pointed cone, so the two lists must be equal. For nets
    with at most 11 places (transitions) also by brute force over all vectors with
    entries 0..2 (0..3 up to 8): every such semiflow must contain the support of a
    returned invariant, and none may lie strictly inside one (a minimal-support
    vector can have larger entries, so the small ones are not compared as a list).
  * minimal siphons and traps by enumerating every subset of places (<= 20 places);
  * ordinary / free-choice / extended free-choice from the arcs;
  * Commoner's condition (every minimal siphon holds a trap marked at M0, the trap
    found as the union of all traps inside it by brute force);
  * the reachability graph by breadth-first search with capacities (the
    autopark-petri toolspecific block), its dead markings and the shortest firing
    sequence to the first one (transitions tried in document order).

and compares each with `cargo run -p petri --example structure -- FILE` (JSON).
With --random N it first writes N seeded random nets (2..7 places, 1..7
transitions, weights 1..2) into DIR. Exit status 1 on any difference.

Usage:
  python3 -m venv /tmp/pstruct && /tmp/pstruct/bin/pip install numpy sympy pycddlib-standalone
  cargo run -q -p petri --example structure -- --dump /tmp/petri-nets
  /tmp/pstruct/bin/python scripts/crosscheck-petri-structure.py /tmp/petri-nets --random 200
"""
import argparse
import itertools
import json
import math
import os
import random
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections import deque
from fractions import Fraction

import cdd
import numpy as np
import sympy

MAX_MARKINGS = 20_000  # passed to the Rust side too


def local(tag):
    return tag.rsplit("}", 1)[-1]


def child_text(elem, *path):
    """Text of the first nested element whose local names follow `path`."""
    cur = [elem]
    for name in path:
        cur = [c for e in cur for c in e if local(c.tag) == name]
        if not cur:
            return None
    return (cur[0].text or "").strip()


def read_pnml(path):
    root = ET.parse(path).getroot()
    places, transitions, arcs = [], [], []
    for e in root.iter():
        tag = local(e.tag)
        if tag == "place":
            m = child_text(e, "initialMarking", "text")
            cap = None
            for ts in e:
                if local(ts.tag) == "toolspecific" and ts.get("tool") == "autopark-petri":
                    c = child_text(ts, "capacity")
                    cap = int(c) if c else None
            places.append((e.get("id"), int(m) if m else 0, cap))
        elif tag == "transition":
            transitions.append(e.get("id"))
        elif tag == "arc":
            w = child_text(e, "inscription", "text")
            arcs.append((e.get("source"), e.get("target"), int(w) if w else 1))
    pidx = {p[0]: i for i, p in enumerate(places)}
    tidx = {t: i for i, t in enumerate(transitions)}
    pre = np.zeros((len(places), len(transitions)), dtype=np.int64)
    post = np.zeros_like(pre)
    for s, t, w in arcs:
        if s in pidx:
            pre[pidx[s], tidx[t]] += w
        else:
            post[pidx[t], tidx[s]] += w
    return {
        "places": [p[0] for p in places],
        "m0": tuple(p[1] for p in places),
        "cap": [p[2] for p in places],
        "transitions": transitions,
        "pre": pre,
        "post": post,
    }


def normalise(v):
    g = 0
    for x in v:
        g = math.gcd(g, int(x))
    return tuple(int(x) // g for x in v)


def rays_cdd(a):
    """Extreme rays of {z >= 0, z^T a = 0} (a: n x m) by double description."""
    n, m = a.shape
    if n == 0:
        return []
    rows = [[0] + [1 if j == i else 0 for j in range(n)] for i in range(n)]
    eq = [[0] + [int(a[i, c]) for i in range(n)] for c in range(m)]
    mat = cdd.matrix_from_array(rows + eq, lin_set=set(range(n, n + m)),
                                rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.copy_generators(cdd.polyhedron_from_matrix(mat))
    out = set()
    for r in gen.array:
        if r[0] != 0:  # the vertex at the origin
            continue
        v = [Fraction(x).limit_denominator(10**6) for x in r[1:]]
        den = math.lcm(*[x.denominator for x in v])
        iv = normalise([abs(x * den) for x in v])
        assert all(x >= 0 for x in iv) and any(iv)
        assert not np.any(np.array(iv, dtype=np.int64) @ a), f"cdd ray {iv} is no semiflow"
        out.add(iv)
    return sorted(out, key=lambda v: ([i for i, x in enumerate(v) if x], v))


def small_semiflows(a):
    """Every non-zero semiflow with entries 0..3 (n <= 8) or 0..2 (n <= 11), as
    supports (frozensets); None for bigger nets."""
    n, _ = a.shape
    top = 3 if n <= 8 else 2 if n <= 11 else None
    if top is None or n == 0:
        return None
    grid = np.array(list(itertools.product(range(top + 1), repeat=n)), dtype=np.int64)[1:]
    flows = grid[~np.any(grid @ a, axis=1)]
    return {frozenset(np.nonzero(v)[0].tolist()) for v in flows}


def brute_force_agrees(got, a):
    """Brute-force checks that hold whatever the size of the entries: every small
    semiflow contains the support of a returned invariant (completeness), and
    none lies strictly inside a returned support (minimality). None if too big."""
    small = small_semiflows(a)
    if small is None:
        return None
    supports = [frozenset(i for i, x in enumerate(v) if x) for v in got]
    complete = all(any(s <= f for s in supports) for f in small)
    minimal = not any(f < s for f in small for s in supports)
    return complete and minimal, len(small)


def set_family(net, want):
    """Minimal siphons ('siphon') or traps ('trap'), and a membership test."""
    pre, post = net["pre"], net["post"]
    n, m = pre.shape
    inputs = [{p for p in range(n) if pre[p, t]} for t in range(m)]
    outputs = [{p for p in range(n) if post[p, t]} for t in range(m)]

    def is_family(mask):
        s = {p for p in range(n) if mask >> p & 1}
        into = {t for t in range(m) if outputs[t] & s}   # •S
        out = {t for t in range(m) if inputs[t] & s}     # S•
        return into <= out if want == "siphon" else out <= into

    if n > 20:
        return None, is_family
    members = [mask for mask in range(1, 1 << n) if is_family(mask)]
    minimal = [a for a in members if not any(b != a and b & a == b for b in members)]
    return sorted(minimal, key=lambda x: (bin(x).count("1"), [p for p in range(n) if x >> p & 1])), is_family


def names(net, mask):
    return [p for i, p in enumerate(net["places"]) if mask >> i & 1]


def classes(net):
    pre, post = net["pre"], net["post"]
    n, m = pre.shape
    ordinary = bool(np.all((pre <= 1) & (post <= 1)))
    inputs = [frozenset(p for p in range(n) if pre[p, t]) for t in range(m)]
    outs = [sum(1 for t in range(m) if pre[p, t]) for p in range(n)]
    fc = ordinary and all(len(inputs[t]) == 1 or all(outs[p] <= 1 for p in inputs[t]) for t in range(m))
    efc = ordinary and all(not (a & b) or a == b for a, b in itertools.combinations(inputs, 2))
    return ordinary, fc, efc


def explore(net):
    """BFS over markings; (markings, dead indices, parent map, complete)."""
    pre, post, cap = net["pre"], net["post"], net["cap"]
    n, m = pre.shape
    m0 = net["m0"]
    seen = {m0: 0}
    order = [m0]
    parent = [None]
    i = 0
    complete = True
    while i < len(order):
        cur = order[i]
        for t in range(m):
            if any(cur[p] < pre[p, t] for p in range(n)):
                continue
            nxt = tuple(int(cur[p] - pre[p, t] + post[p, t]) for p in range(n))
            if any(cap[p] is not None and nxt[p] > cap[p] for p in range(n)):
                continue
            if nxt not in seen:
                if len(order) >= MAX_MARKINGS:
                    return order, parent, False
                seen[nxt] = len(order)
                order.append(nxt)
                parent.append((i, t))
        i += 1
    return order, parent, complete


def enabled_any(net, mk):
    pre, post, cap = net["pre"], net["post"], net["cap"]
    n, m = pre.shape
    for t in range(m):
        if all(mk[p] >= pre[p, t] for p in range(n)):
            if all(cap[p] is None or mk[p] - pre[p, t] + post[p, t] <= cap[p] for p in range(n)):
                return True
    return False


def rust_report(repo, path):
    out = subprocess.run(
        ["cargo", "run", "-q", "-p", "petri", "--example", "structure", "--", path, str(MAX_MARKINGS)],
        cwd=repo, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def write_random(dirname, count, seed=15):
    rng = random.Random(seed)
    for k in range(count):
        np_, nt = rng.randint(2, 7), rng.randint(1, 7)
        lines = ['<?xml version="1.0"?>',
                 '<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">',
                 f'<net id="r{k}" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="pg">']
        for p in range(np_):
            lines.append(f'<place id="p{p}"><initialMarking><text>{rng.randint(0, 2)}</text></initialMarking></place>')
        arcs = 0
        for t in range(nt):
            lines.append(f'<transition id="t{t}"/>')
            for src in (True, False):
                for p in rng.sample(range(np_), rng.randint(0, min(2, np_))):
                    w = 1 if rng.random() < 0.7 else 2
                    s, d = (f"p{p}", f"t{t}") if src else (f"t{t}", f"p{p}")
                    lines.append(f'<arc id="a{arcs}" source="{s}" target="{d}"><inscription><text>{w}</text></inscription></arc>')
                    arcs += 1
        lines.append("</page></net></pnml>")
        with open(os.path.join(dirname, f"random-{k:03}.pnml"), "w") as f:
            f.write("\n".join(lines) + "\n")


def check(net, rust):
    """List of (what, ok, detail) comparisons for one net."""
    res = []
    w = net["post"] - net["pre"]
    for kind, a, key in (("P-invariants", w, "p_invariants"), ("T-invariants", w.T, "t_invariants")):
        got = [tuple(v) for v in rust[key]]
        dd = rays_cdd(a)
        res.append((f"{kind} (cdd)", got == dd, f"{len(got)} vs {len(dd)}"))
        bf = brute_force_agrees(got, a)
        if bf is not None:
            res.append((f"{kind} (brute force)", bf[0], f"{bf[1]} small semiflows"))
    rank = sympy.Matrix(w.tolist()).rank() if w.size else 0
    res.append(("rank W (sympy), info", True, str(rank)))
    fams = {}
    for fam in ("siphon", "trap"):
        minimal, is_family = set_family(net, fam)
        fams[fam] = (minimal, is_family)
        if minimal is None:
            continue
        want = [names(net, s) for s in minimal]
        res.append((f"minimal {fam}s", rust[f"minimal_{fam}s"] == want, f"{len(want)}"))
    ordinary, fc, efc = classes(net)
    res.append(("ordinary/FC/EFC", (rust["ordinary"], rust["free_choice"], rust["extended_free_choice"]) == (ordinary, fc, efc), f"{ordinary}/{fc}/{efc}"))
    siphons, _ = fams["siphon"]
    _, is_trap = fams["trap"]
    if siphons is not None:
        failing = []
        for s in siphons:
            trap = 0
            sub = s
            while True:  # every non-empty subset of s
                if is_trap(sub):
                    trap |= sub
                if sub == 0:
                    break
                sub = (sub - 1) & s
            if not any(trap >> p & 1 and net["m0"][p] > 0 for p in range(len(net["places"]))):
                failing.append(s)
        holds = not failing
        ce = names(net, failing[0]) if failing else None
        c = rust["commoner"]
        res.append(("Commoner holds / counterexample", (c["holds"], c["counterexample"]) == (holds, ce), f"{holds} {ce}"))
    order, parent, complete = explore(net)
    dead = [i for i, mk in enumerate(order) if not enabled_any(net, mk)]
    d = rust["deadlock"]["report"]
    if dead:
        seq, at = [], dead[0]
        while parent[at] is not None:
            at, t = parent[at]
            seq.append(net["transitions"][t])
        seq.reverse()
        ok = "Deadlock" in d and d["Deadlock"]["trace"]["labels"] == seq \
            and d["Deadlock"]["dead_markings"] == len(dead) and d["Deadlock"]["explored"] == len(order) \
            and tuple(d["Deadlock"]["trace"]["markings"][-1]) == order[dead[0]]
        res.append(("deadlock trace", ok, f"{' '.join(seq) or '(M0)'}; {len(dead)} dead of {len(order)}"))
    elif complete:
        res.append(("no deadlock", d == {"NoDeadlock": {"markings": len(order)}}, f"{len(order)} markings"))
    else:
        res.append(("bound reached", "BoundReached" in d, f"{len(order)} markings"))
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--random", type=int, default=0, help="also write and check N random nets")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args()
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if args.random:
        write_random(args.dir, args.random)
    files = sorted(f for f in os.listdir(args.dir) if f.endswith(".pnml"))
    bad = 0
    counts = {}
    for f in files:
        path = os.path.join(args.dir, f)
        net = read_pnml(path)
        rust = rust_report(repo, path)
        results = check(net, rust)
        for what, ok, _ in results:
            counts.setdefault(what, [0, 0])[0 if ok else 1] += 1
        wrong = [r for r in results if not r[1]]
        bad += bool(wrong)
        if wrong or args.verbose or not f.startswith("random-"):
            status = "DIFFERS" if wrong else "ok"
            print(f"{f}: {status}")
            for what, ok, detail in results:
                if args.verbose or not ok or not f.startswith("random-"):
                    print(f"    {'ok  ' if ok else 'DIFF'} {what}: {detail}")
    print("summary (agree / differ):")
    for what, (ok, ko) in counts.items():
        print(f"    {what}: {ok} / {ko}")
    print(f"{len(files) - bad} nets agree, {bad} differ")
    print(f"versions: python {sys.version.split()[0]}, numpy {np.__version__}, sympy {sympy.__version__}, "
          f"pycddlib-standalone (cdd module {getattr(cdd, '__version__', 'n/a')})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
