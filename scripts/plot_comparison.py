#!/usr/bin/env python3
"""Plot a granflow comparison: R_c(z) and W(z) of continuum, DEM and experiment, and omega(r)
profiles at three heights where the runs wrote them (omega_profiles.csv, dem_omega_profiles.csv:
z,r,omega with omega = u_theta / r in rad/s).

Called by `granflow compare`; reads comparison.csv / comparison.json from --out and writes
comparison.png there (atomically). Columns are read by name."""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402

plt = gio.require_matplotlib()  # exit code 75 without matplotlib: granflow notes it, no failure


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if line.strip() and not line.startswith("#")]
    reader = csv.DictReader(rows)
    table = {name: [] for name in reader.fieldnames}
    for row in reader:
        for name in reader.fieldnames:
            try:
                table[name].append(float(row[name]))
            except ValueError:
                table[name].append(row[name])
    return table


def profiles(directory, names):
    for name in names:
        path = os.path.join(directory, name)
        if os.path.exists(path):
            return read_csv(path)
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", required=True)
    parser.add_argument("--continuum", required=True)
    parser.add_argument("--dem")
    args = parser.parse_args()

    comparison = read_csv(os.path.join(args.out, "comparison.csv"))
    with open(os.path.join(args.out, "comparison.json")) as f:
        summary = json.load(f)

    prof_c = profiles(args.continuum, ["omega_profiles.csv"])
    prof_d = profiles(args.dem, ["dem_omega_profiles.csv", "omega_profiles.csv"]) if args.dem else None
    n_panels = 3 if (prof_c or prof_d) else 2
    fig, axes = plt.subplots(1, n_panels, figsize=(5 * n_panels, 4.5))
    mm = 1e3
    z = [v * mm for v in comparison["z"]]
    # Full continuum band (comparison.csv holds only the heights in common with the DEM).
    band_c = read_csv(os.path.join(args.continuum, "shear_band.csv"))
    z_c = [v * mm for v in band_c["z"]]

    for ax, column, label in ((axes[0], "R_c", "band centre R_c [mm]"),
                              (axes[1], "W", "band width W [mm]")):
        ax.plot([v * mm for v in band_c[column]], z_c, "-", label="continuum")
        if args.dem:
            err = [v * mm if isinstance(v, float) and math.isfinite(v) else 0.0
                   for v in comparison[column + "_error_dem"]]
            ax.errorbar([v * mm for v in comparison[column + "_dem"]], z, xerr=err, fmt="o", ms=3,
                        label="DEM")
        for band in summary.get("experiment", []):
            ax.errorbar([band[column] * mm], [summary["continuum"]["z_surface"] * mm],
                        xerr=[(band[column + "_error"] or 0.0) * mm], fmt="s", label=band["label"])
        ax.set_xlabel(label)
        ax.set_ylabel("height z [mm]")
        ax.legend(fontsize=7)

    if n_panels == 3:
        ax = axes[2]
        for prof, style, name in ((prof_c, "-", "continuum"), (prof_d, "o", "DEM")):
            if not prof:
                continue
            heights = sorted(set(prof["z"]))
            picks = [heights[int(round(k * (len(heights) - 1)))] for k in (0.25, 0.5, 0.9)]
            for h in picks:
                rs = [r for r, zz in zip(prof["r"], prof["z"]) if zz == h]
                om = [o for o, zz in zip(prof["omega"], prof["z"]) if zz == h]
                ax.plot([r * mm for r in rs], om, style, ms=3,
                        label=f"{name} z = {h * mm:.1f} mm")
        ax.set_xlabel("r [mm]")
        ax.set_ylabel("omega = u_theta / r [rad/s]")
        ax.legend(fontsize=7)

    fig.tight_layout()
    target = os.path.join(args.out, "comparison.png")
    tmp = target + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
