#!/usr/bin/env python3
"""Figures from pdtrack's outputs (matplotlib; pip install matplotlib).

  plot_results.py tables RESULTS.json --out tables.png
      bars of the normalised tables (World, Linear Comp and the feed-forward
      compensation, those present, against Local = 1),
      one panel per scale, All and Leaf blocks.
  plot_results.py timeline CSV_DIR --body right_hand --clip humanoid3d_kick --scale 1.1 --out t.png
      linear and angular error over time of one body, one line per method,
      from the per-step CSV files of `pdtrack eval --csv CSV_DIR`.
  plot_results.py sweep SWEEP.json --out sweep.png
      mean errors against the swept parameter of `pdtrack sweep --json`.

Outputs are never overwritten unless --force is given.
"""
import argparse
import csv
import json
import os
import sys
from collections import defaultdict


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _check_out(path, force):
    if os.path.exists(path) and not force:
        sys.exit(f"plot_results: {path} exists; not overwritten (pass --force)")


KEYS = [("mean_angular_deg", "mean angular"), ("mean_linear_cm", "mean linear"),
        ("max_angular_deg", "max angular"), ("max_linear_cm", "max linear")]
NAMES = {"local": "Local Space", "world": "World Space", "lincomp": "Linear Comp", "ffcomp": "Feed-fwd Comp"}
COLOURS = {"world": "tab:blue", "lincomp": "tab:orange", "ffcomp": "tab:green"}


def tables(args):
    with open(args.results) as f:
        data = json.load(f)
    by = {(r["method"], r["scale"]): r for r in data["results"]}
    scales = sorted({r["scale"] for r in data["results"]})
    methods = [m for m in ("world", "lincomp", "ffcomp") if any(r["method"] == m for r in data["results"])]
    width = 0.8 / max(1, len(methods))
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(scales), figsize=(6 * len(scales), 4), squeeze=False)
    for ax, scale in zip(axes[0], scales):
        base = by.get(("local", scale))
        if base is None:
            sys.exit("plot_results: the results have no local method to normalise by")
        labels, x = [], 0
        for block in ("all", "leaf"):
            for key, label in KEYS:
                for k, method in enumerate(methods):
                    r = by.get((method, scale))
                    if r is None:
                        continue
                    v = r[block][key] / base[block][key]
                    ax.bar(x + width * k, v, width=0.95 * width, color=COLOURS[method],
                           label=NAMES[method] if x == 0 else None)
                labels.append(f"{block}\n{label}")
                x += 1
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xticks([i + width * (len(methods) - 1) / 2 for i in range(len(labels))])
        ax.set_xticklabels(labels, fontsize=7)
        ax.set_title(f"normalised to Local Space, scale {scale:g}")
        ax.legend()
    fig.tight_layout()
    _check_out(args.out, args.force)
    fig.savefig(args.out, dpi=120)


def timeline(args):
    series = {}
    for name in sorted(os.listdir(args.csv_dir)):
        if not name.endswith(".csv") or not name.startswith(args.clip + "_"):
            continue
        stem = name[:-4]
        method, scale = stem[len(args.clip) + 1:].rsplit("_scale", 1)
        if abs(float(scale) - args.scale) > 1e-9:
            continue
        t, ang, lin = [], [], []
        with open(os.path.join(args.csv_dir, name)) as f:
            for row in csv.DictReader(f):
                if row["body"] == args.body:
                    t.append(float(row["time_s"]))
                    ang.append(float(row["angular_deg"]))
                    lin.append(float(row["linear_cm"]))
        series[method] = (t, ang, lin)
    if not series:
        sys.exit(f"plot_results: no CSV for clip {args.clip} at scale {args.scale:g} in {args.csv_dir}")
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for method, (t, ang, lin) in sorted(series.items()):
        a1.plot(t, lin, label=NAMES.get(method, method), lw=0.9)
        a2.plot(t, ang, label=NAMES.get(method, method), lw=0.9)
    a1.set_ylabel("linear error (cm)")
    a2.set_ylabel("angular error (deg)")
    a2.set_xlabel("time (s)")
    a1.set_title(f"{args.body}, {args.clip}, scale {args.scale:g}")
    a1.legend()
    fig.tight_layout()
    _check_out(args.out, args.force)
    fig.savefig(args.out, dpi=120)


def sweep(args):
    with open(args.sweep) as f:
        data = json.load(f)
    curves = defaultdict(lambda: defaultdict(list))
    for p in data["points"]:
        for r in p["results"]:
            for key, _ in KEYS[:2]:
                for block in ("all", "leaf"):
                    curves[(block, key)][r["method"]].append((p["value"], r[block][key]))
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, ((block, key), methods) in zip(axes.flat, sorted(curves.items())):
        for method, pts in sorted(methods.items()):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=NAMES.get(method, method))
        ax.set_title(f"{block}: {key}")
        ax.set_xlabel(data["param"])
        ax.legend()
    fig.tight_layout()
    _check_out(args.out, args.force)
    fig.savefig(args.out, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("tables")
    t.add_argument("results")
    t.set_defaults(fn=tables)
    tl = sub.add_parser("timeline")
    tl.add_argument("csv_dir")
    tl.add_argument("--body", default="right_hand")
    tl.add_argument("--clip", required=True)
    tl.add_argument("--scale", type=float, default=1.0)
    tl.set_defaults(fn=timeline)
    s = sub.add_parser("sweep")
    s.add_argument("sweep")
    s.set_defaults(fn=sweep)
    for p in (t, tl, s):
        p.add_argument("--out", required=True)
        p.add_argument("--force", action="store_true")
    args = ap.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
