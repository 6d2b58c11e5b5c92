#!/usr/bin/env python3
"""The contact-aware controller's residual against its tracking, from the
JSONs of `pdtrack eval --contact-aware --json FILE` (matplotlib; pip install
matplotlib). docs/contact-control.md, "The flat-sole rule", has the commands.

  plot_contact_control.py tradeoff EVAL.json... --out tradeoff.png [--title T] [--goal PCT]
      one point per file, method and scale: the contact-aware residual root
      force (mean, % of body weight) against the tracking ratio (the aware
      mean angular error over the contact-unaware one on the same floor).
      A method's points are joined in the order of the files' value of
      ContactControl::max_sole_tilt_deg, one line per method and solver
      iterations (solid: the most iterations given), each point labelled
      with its tilt. The contact-unaware controller sits at ratio 1 and its
      own residual (a cross per method). --goal PCT shades issue 14's goal:
      a residual below PCT within 1.3x of the unaware tracking.

Outputs are never overwritten unless --force is given.
"""
import argparse
import json
import os
import sys
from collections import defaultdict

NAMES = {"local": "Local", "world": "World", "lincomp": "Linear Comp", "ffcomp": "Feed-fwd Comp"}
COLOURS = {"local": "tab:grey", "world": "tab:blue", "lincomp": "tab:orange", "ffcomp": "tab:green"}


def _load(path):
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_contact_control: {path}: {e}")
    if "contact_aware" not in j or "contact_mode" not in j:
        sys.exit(f"plot_contact_control: {path}: not a `pdtrack eval --contact-aware` JSON "
                 "(no 'contact_aware' or 'contact_mode')")
    return j


def _points(paths):
    """(method, scale, iterations) -> [(tilt, ratio, residual)]; (method, scale) -> unaware residuals."""
    series, unaware = defaultdict(list), defaultdict(list)
    for path in paths:
        j = _load(path)
        config = j["contact_aware"]["config"]
        tilt = config.get("max_sole_tilt_deg", 5.0)
        iterations = config.get("solver_iterations", 10)
        base = {(r["method"], r["scale"]): r for r in j["contact_mode"]["results"]}
        for r in j["contact_aware"]["results"]:
            u = base[(r["method"], r["scale"])]
            ratio = r["all"]["mean_angular_deg"] / u["all"]["mean_angular_deg"]
            series[(r["method"], r["scale"], iterations)].append(
                (tilt, ratio, r["contact"]["residual_root_force_mean_pct_bw"]))
            unaware[(r["method"], r["scale"])].append(u["contact"]["residual_root_force_mean_pct_bw"])
    return series, unaware


def tradeoff(paths, out, title, goal_pct):
    series, unaware = _points(paths)  # bad input is named before matplotlib is needed
    try:
        import matplotlib
    except ImportError:
        sys.exit("plot_contact_control: needs matplotlib (pip install matplotlib)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    most = max(k[2] for k in series)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for (method, scale, iterations), pts in sorted(series.items()):
        pts.sort()
        label = f"{NAMES.get(method, method)}, {iterations} iterations" + ("" if scale == 1.0 else f", x{scale}")
        ax.plot([p[1] for p in pts], [p[2] for p in pts], "-o" if iterations == most else "--o", ms=4,
                color=COLOURS.get(method, "black"), alpha=1.0 if iterations == most else 0.5, label=label)
        if iterations == most:
            for tilt, ratio, residual in pts:
                ax.annotate(f"{tilt:g}°", (ratio, residual), textcoords="offset points", xytext=(4, 3), fontsize=7)
    for (method, scale), values in sorted(unaware.items()):
        ax.plot([1.0], [sum(values) / len(values)], "x", ms=8, color=COLOURS.get(method, "black"))
    if goal_pct > 0:
        ax.add_patch(plt.Rectangle((0.0, 0.0), 1.3, goal_pct, color="tab:green", alpha=0.2, lw=0,
                                   label=f"goal: < {goal_pct:g}% within 1.3x"))
    ax.set_xlim(left=0.8)
    ax.set_xlabel("tracking ratio: mean angular error, aware / unaware")
    ax.set_ylabel("residual root force, mean (% of body weight)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.set_title(title or "contact-aware: residual against tracking (x: contact-unaware)", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["tradeoff"])
    p.add_argument("files", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--title", default="")
    p.add_argument("--goal", type=float, default=0.0, help="shade a residual below this %% within 1.3x")
    p.add_argument("--force", action="store_true")
    a = p.parse_args()
    if os.path.exists(a.out) and not a.force:
        sys.exit(f"plot_contact_control: {a.out} exists; not overwritten (pass --force)")
    tradeoff(a.files, a.out, a.title, a.goal)


if __name__ == "__main__":
    main()
