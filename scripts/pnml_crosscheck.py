#!/usr/bin/env python3
"""Count the reachable markings of a PNML net with pm4py's own firing rule.

An independent check of `autopark net`: pm4py reads the exported PNML (its own
parser, its own initial marking) and a breadth-first search over
pm4py.objects.petri_net.semantics (enabled_transitions / execute) counts the
markings reachable from M0. Place capacities are not part of pm4py's semantics;
the lot net never needs them (one car token, one token per Free place).

Usage:  python3 scripts/pnml_crosscheck.py out/net/net.pnml [--max N]
Prints: "pm4py: <places> places, <transitions> transitions, <n> reachable markings"
"""

import argparse
import sys
from collections import deque


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pnml", help="PNML file written by `autopark net`")
    ap.add_argument("--max", type=int, default=1_000_000,
                    help="stop after this many markings (reported)")
    args = ap.parse_args()
    try:
        # pm4py prints a banner on import and warns about the missing final
        # marking; keep stdout for the count.
        import contextlib
        import warnings
        warnings.filterwarnings("ignore")
        with contextlib.redirect_stdout(sys.stderr):
            import pm4py
            from pm4py.objects.petri_net import semantics
    except ImportError:
        print("pm4py is not installed: python3 -m venv /tmp/pm && /tmp/pm/bin/pip install pm4py",
              file=sys.stderr)
        return 2
    try:
        net, im, _fm = pm4py.read_pnml(args.pnml)
    except Exception as e:  # pm4py raises assorted parser errors
        print(f"cannot read {args.pnml}: {e}", file=sys.stderr)
        return 1

    def key(m):
        # A marking as a hashable, order-free value: (place name, tokens) pairs.
        return frozenset((p.name, n) for p, n in m.items() if n > 0)

    seen = {key(im)}
    queue = deque([im])
    edges = 0
    truncated = False
    while queue:
        m = queue.popleft()
        for t in semantics.enabled_transitions(net, m):
            m2 = semantics.execute(t, net, m)
            edges += 1
            k = key(m2)
            if k not in seen:
                if len(seen) >= args.max:
                    truncated = True
                    continue
                seen.add(k)
                queue.append(m2)
    print(f"pm4py: {len(net.places)} places, {len(net.transitions)} transitions, "
          f"{len(seen)} reachable markings, {edges} firings"
          + (" (truncated)" if truncated else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
