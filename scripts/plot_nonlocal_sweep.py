#!/usr/bin/python3
"""Filling-height and grain-size sweep of the split-bottom cell: nonlocal fluidity (NGF) against
the local generalized law; surface band width W against H on log-log axes with the W ~ H^(2/3)
law and the Table 7.1 experiments.

  plot_nonlocal_sweep.py --run SOLVER --work DIR   run the solves, write the table, plot
  plot_nonlocal_sweep.py                            plot from the committed table

SOLVER is an executable with the `granflow solve` interface (FILE.prm --set ...), e.g. the
`granflow` binary or the `nonlocal_solve` test driver.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TABLE = os.path.join(ROOT, "docs", "figures", "nonlocal_sweep.csv")
FIGURE = os.path.join(ROOT, "docs", "figures", "nonlocal_width_vs_height.png")
PROFILES = os.path.join(ROOT, "docs", "figures", "nonlocal_centre_H40.csv")

HEIGHTS_MM = [13, 18, 23, 28, 32, 38, 40, 45, 50]
DIAMETERS_MM = [1.7, 2.2, 3.0]
# Table 7.1 (thesis, dry glass beads, f = 0.03 rev/s): H, W exp. 1, W exp. 2 [mm]
TABLE_7_1 = [(13, 6.17, 6.43), (18, 6.38, 5.92), (23, 6.81, 7.25), (28, 6.92, 6.95),
             (32, 7.25, 7.17), (38, 8.68, 7.71)]

CASES = {
    "ngf": os.path.join(ROOT, "parameter_files", "split_bottom_nonlocal.prm"),
    "ngf_generalized": os.path.join(ROOT, "parameter_files", "split_bottom_nonlocal.prm"),
    "local": os.path.join(ROOT, "parameter_files", "split_bottom_dry.prm"),
}
EXTRA = {"ngf_generalized": ["Rheology/Nonlocal/Local law=generalized"]}


def solve(solver, model, H_mm, d_mm, work):
    out = os.path.join(work, f"{model}_H{H_mm:g}_d{d_mm:g}")
    sets = [f"Geometry/Filling height={H_mm * 1e-3:.6g}",
            f"Rheology/Material/Particle diameter={d_mm * 1e-3:.6g}",
            f"Output/Directory={out}", "Output/Quiet=true", "Output/Write fields=false"]
    sets += EXTRA.get(model, [])
    cmd = [solver, CASES[model]]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"{model} H={H_mm} d={d_mm}: failed ({r.returncode}) {r.stderr.strip()[:300]}",
              file=sys.stderr)
        return None
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "shear_band.csv")) as f:
        bands = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return summary, bands


def run(solver, work):
    rows = []
    profiles = {}
    jobs = [(m, H, 2.2) for m in ("ngf", "local") for H in HEIGHTS_MM]
    jobs += [("ngf", 40, d) for d in DIAMETERS_MM if d != 2.2]
    jobs += [("local", 40, d) for d in DIAMETERS_MM if d != 2.2]
    jobs += [("ngf_generalized", 40, 2.2)]
    for model, H, d in jobs:
        res = solve(solver, model, H, d, work)
        if res is None:
            continue
        s, bands = res
        rows.append({"model": model, "H_mm": H, "d_mm": d,
                     "W_surface_mm": 1e3 * s["W_surface_m"],
                     "R_c_surface_mm": 1e3 * s["R_c_surface_m"],
                     "W_mid_mm": 1e3 * s["W_mid_height_m"],
                     "R_c_mid_mm": 1e3 * s["R_c_mid_height_m"],
                     "torque_Nm": s["torque_rotating_Nm"],
                     "newton_iterations": s["newton_iterations"],
                     "wall_time_s": s["wall_time_s"]})
        print(rows[-1], flush=True)
        if H == 40 and d == 2.2:
            profiles[model] = [(float(b["z"]), float(b["R_c"]), float(b["W"])) for b in bands]
    with open(TABLE, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    if "ngf" in profiles and "local" in profiles:
        with open(PROFILES, "w") as f:
            f.write("z_mm,R_c_ngf_mm,W_ngf_mm,R_c_local_mm,W_local_mm\n")
            for (z, rn, wn), (_, rl, wl) in zip(profiles["ngf"], profiles["local"]):
                f.write(f"{1e3 * z:.4g},{1e3 * rn:.5g},{1e3 * wn:.5g},{1e3 * rl:.5g},"
                        f"{1e3 * wl:.5g}\n")


def power_law(points):
    """Least-squares exponent and prefactor of W = c H^n."""
    xs = [math.log(h) for h, _ in points]
    ys = [math.log(w) for _, w in points]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return slope, math.exp(my - slope * mx)


def plot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(TABLE) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    styles = {"ngf": ("o-", "C0", "nonlocal fluidity (A = 0.48)"),
              "local": ("s-", "C3", "local generalized law")}
    for model, (style, colour, label) in styles.items():
        pts = sorted((float(r["H_mm"]), float(r["W_surface_mm"])) for r in rows
                     if r["model"] == model and float(r["d_mm"]) == 2.2)
        if len(pts) < 2:
            continue
        n, c = power_law(pts)
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, color=colour,
                  label=f"{label}: W ~ H^{n:.2f}")
        print(f"{model}: exponent {n:.3f}")
    exp_h = [h for h, _, _ in TABLE_7_1]
    ax.loglog(exp_h, [a for _, a, _ in TABLE_7_1], "k^", mfc="none", label="Table 7.1, exp. 1")
    ax.loglog(exp_h, [b for _, _, b in TABLE_7_1], "kv", mfc="none", label="Table 7.1, exp. 2")
    hs = [13, 50]
    ngf40 = [float(r["W_surface_mm"]) for r in rows
             if r["model"] == "ngf" and float(r["H_mm"]) == 40 and float(r["d_mm"]) == 2.2]
    if ngf40:
        ax.loglog(hs, [ngf40[0] * (h / 40.0) ** (2.0 / 3.0) for h in hs], "k--",
                  label="W ~ H^(2/3) (Fenistein & van Hecke)")
    ax.set_xlabel("filling height H [mm]")
    ax.set_ylabel("surface band width W [mm]")
    ax.set_title("Split-bottom cell, d = 2.2 mm, f = 0.01 rev/s")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIGURE, dpi=120)
    print(f"wrote {FIGURE}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--run", metavar="SOLVER", help="run the sweep with this solver first")
    p.add_argument("--work", default="output/nonlocal_sweep", help="run directories")
    a = p.parse_args()
    if a.run:
        os.makedirs(a.work, exist_ok=True)
        run(a.run, a.work)
    plot()


if __name__ == "__main__":
    main()
