#!/usr/bin/env python3
"""Plot the liquid front x_c(t) (Eq. 6.2) and Q_max(t) from `granflow migrate`'s liquid_front.csv.

usage: plot_liquid_front.py liquid_front.csv [--out liquid_front.png] [--heights z1,z2,...] [--peak]

Solid: x_c on the right (x > centre, r > R_c) side; dash-dot: the left side when it differs
(ring cell); dashed with --peak: the position of the largest Q; dot: sqrt(1.5) W (Sec. 6.4).
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402

plt = gio.require_matplotlib()  # exit code 75 without matplotlib: granflow notes it, no failure


def read_rows(path):
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(lines)
    return [{k: float(v) for k, v in row.items()} for row in reader]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="liquid_front.csv")
    parser.add_argument("--out", default="liquid_front.png", help="PNG to write")
    parser.add_argument("--heights", default="",
                        help="comma-separated heights z [m]; the nearest stored ones are plotted "
                             "(default: all)")
    parser.add_argument("--peak", action="store_true", help="also plot the peak position of Q")
    args = parser.parse_args()

    rows = read_rows(args.csv)
    if not rows:
        sys.exit("no rows in " + args.csv)
    heights = sorted({r["z"] for r in rows})
    if args.heights:
        wanted = [float(z) for z in args.heights.split(",")]
        heights = sorted({min(heights, key=lambda h: abs(h - z)) for z in wanted})

    fig, (ax_front, ax_q) = plt.subplots(1, 2, figsize=(10, 4))
    for i, z in enumerate(heights):
        color = "C%d" % i
        sel = [r for r in rows if r["z"] == z]
        t = [r["t"] for r in sel]
        label = "z = %.1f mm" % (1e3 * z)
        right = [r["x_c_right"] for r in sel]
        left = [r["x_c_left"] for r in sel]
        ax_front.plot(t, [1e3 * x for x in right], "-", color=color,
                      label=label + ", x_c (Eq. 6.2)")
        differs = any(abs(a - b) > 1e-6 * max(abs(a), 1e-30)
                      for a, b in zip(left, right) if not (math.isnan(a) or math.isnan(b)))
        if differs:
            ax_front.plot(t, [1e3 * x for x in left], "-.", color=color,
                          label=label + ", x_c left side")
        if args.peak:
            ax_front.plot(t, [1e3 * r["x_peak_right"] for r in sel], "--", color=color,
                          label=label + ", peak of Q")
        W = sel[0]["W"]
        if not math.isnan(W):
            ax_front.plot([t[0]], [1e3 * math.sqrt(1.5) * W], "o", color=color)
        ax_q.plot(t, [r["Q_max"] for r in sel], "-", color=color, label=label + ", Q_max")
        ax_q.plot(t, [r["Q_min"] for r in sel], ":", color=color, label=label + ", Q_min")
    ax_front.set_xlabel("t [s]")
    ax_front.set_ylabel("distance from band centre [mm]")
    ax_front.set_title("liquid front (dot: sqrt(1.5) W, Sec. 6.4)")
    ax_front.legend(fontsize=7)
    ax_q.set_xlabel("t [s]")
    ax_q.set_ylabel("Q [-]")
    ax_q.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
