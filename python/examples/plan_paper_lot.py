"""Plans paper-lot (the kernel's routes and the GA of Eq. 11) and draws the lot, the
planned path by gear and the car along it with matplotlib.

    python python/examples/plan_paper_lot.py [--out plan_paper_lot.png] [--seed N]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

import autopark as ap  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parents[1] / "scenarios" / "paper-lot.toml"


def footprint(x, y, th, v):
    """The car's outline at rear-axle pose (x, y, th)."""
    back, front, half = -v["rear_overhang"], v["length"] - v["rear_overhang"], v["width"] / 2
    c, s = math.cos(th), math.sin(th)
    return [(x + c * a - s * b, y + s * a + c * b) for a, b in
            ((back, -half), (front, -half), (front, half), (back, half))]


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--out", default="plan_paper_lot.png")
    ap_.add_argument("--seed", type=int, default=None)
    args = ap_.parse_args()

    sc = ap.Scenario.from_toml(SCENARIO)
    p = ap.plan(sc, seed=args.seed)
    rec = p.to_dict()
    fields = sc.to_dict()

    fig, ax = plt.subplots(figsize=(11, 4.6))
    area = fields["drivable"]
    ax.add_patch(Polygon(area, closed=True, fill=False, ec="0.4", lw=1, ls="--"))
    for obs in rec["world"]["obstacles"]:
        ax.add_patch(Polygon(obs, closed=True, fc="0.75", ec="0.35", lw=0.8))
    for s in fields["spaces"]:
        c, sn = math.cos(math.radians(s["heading_deg"])), math.sin(math.radians(s["heading_deg"]))
        hl, hw = s["length_m"] / 2, s["width_m"] / 2
        corners = [(s["center"][0] + c * a - sn * b, s["center"][1] + sn * a + c * b)
                   for a, b in ((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw))]
        ax.add_patch(Polygon(corners, closed=True, fill=False, ec="0.5", lw=0.6, ls=":"))
        ax.text(s["center"][0], s["center"][1], s["id"], ha="center", va="center", fontsize=8, color="0.2")
    path = p.path
    for gear, colour in (("forward", "tab:blue"), ("reverse", "tab:red")):
        for k in sorted(set(path["segment"][path["gear"] == gear])):
            seg = path[path["segment"] == k]
            ax.plot(seg["x"], seg["y"], color=colour, lw=2,
                    label=gear if k == min(path["segment"][path["gear"] == gear]) else None)
    step = max(1, len(path) // 12)
    for q in list(path[::step]) + [path[-1]]:
        ax.add_patch(Polygon(footprint(q["x"], q["y"], q["theta"], rec["vehicle"]),
                             closed=True, fill=False, ec="tab:green", lw=0.7, alpha=0.8))
    xs, ys = zip(*area)
    ax.set_xlim(min(xs) - 0.5, max(xs) + 0.5)
    ax.set_ylim(min(ys) - 0.5, max(ys) + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{sc.name}: space {p.space}, D = {p.length_m:.2f} m, "
                 f"{p.gear_changes} gear runs, route {' -> '.join(p.route)}", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)
    print(f"planned {p.space}: {p.length_m:.2f} m, {p.gear_changes} gear runs; wrote {args.out}")


if __name__ == "__main__":
    main()
