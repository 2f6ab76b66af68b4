#!/usr/bin/python3
"""Compare DEM runs of the same split-bottom cell (granflow snapshots and LAMMPS dumps) at the
same averaging: every run is coarse-grained by `granflow cg` with the same kernel, grid and time
window, then per height the erf fit omega(r) = A + B erf((r - R_c)/W) (Eq. 2.28) gives R_c(z) and
W(z). Also the inner-zone rotation (mean omega/(2 pi f) of the free grains with
R_i < r < R_i + inner_width, per snapshot, from the time-averaged velocities), and the torque on
the rotating walls (full cell: x 360/phi_w for wedges) with its fluctuations.

The first run named in --runs is the reference of the differences (the targets of docs/dem.md:
|dR_c| <= 1 mm, W within 15 %, torque within 10 %, inner zone <= 0.03 of the wall rate).
Writes WORK/NAME.json, WORK/NAME.md and WORK/NAME.png (--name, default comparison).

  compare_dem_runs.py --granflow build/granflow --work output/dem_validation \
      --runs lammps ring360 wedge60 [--start 1.0] [--end 1e30]
A run directory holding in.granflow is a LAMMPS run (its cg_lammps.prm is used), otherwise a
granflow dem output directory."""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from granflow_io import read_csv as read_table  # noqa: E402  (CSV with '#' lines, by column)

try:
    import h5py
except ImportError:  # pragma: no cover - the install script installs python3-h5py
    h5py = None


def is_lammps(directory):
    return os.path.exists(os.path.join(directory, "in.granflow"))


def coarse_grain(granflow, run_dir, out_dir, start, end, width):
    """granflow cg of one run with the common settings; returns the cg output directory."""
    if os.path.exists(os.path.join(out_dir, "cg_fields.csv")):
        return out_dir
    common = [
        "--set", "Input/Start time=%g" % start,
        "--set", "Input/End time=%g" % end,
        "--set", "Coarse graining/Width=%g" % width,
        "--set", "Coarse graining/Width unit=diameters",
        "--set", "Output/Directory=" + out_dir,
    ]
    if is_lammps(run_dir):
        cmd = [granflow, "cg", os.path.join(run_dir, "cg_lammps.prm"),
               "--set", "Input/Particle file=" + os.path.join(run_dir, "particles.dump"),
               "--set", "Input/Contact file=" + os.path.join(run_dir, "contacts.dump")] + common
    else:
        prm = os.path.join(out_dir + ".prm")
        os.makedirs(os.path.dirname(prm), exist_ok=True)
        with open(prm, "w") as f:
            f.write("subsection Input\n  set Format = granflow\nend\n"
                    "subsection Material\n  set Contact stiffness = 120\nend\n")
        cmd = [granflow, "cg", prm,
               "--set", "Input/Snapshot files=" + os.path.join(run_dir, "snapshots", "snapshot_*.h5")] + common
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return out_dir


def erf_fit(r, omega):
    from scipy.optimize import curve_fit
    from scipy.special import erf

    ok = np.isfinite(omega)
    r, omega = r[ok], omega[ok]
    if len(r) < 6:
        return None
    model = lambda x, a, b, c, w: a + b * erf((x - c) / w)  # noqa: E731
    k = np.argmin(np.abs(omega - 0.5 * (omega.min() + omega.max())))
    try:
        p, cov = curve_fit(model, r, omega, p0=[0.5, 0.5, r[k], 0.005], maxfev=20000)
    except RuntimeError:
        return None
    if not (r.min() < p[2] < r.max()) or abs(p[3]) > r.max() - r.min():
        return None
    return {"R_c": p[2], "W": abs(p[3]), "A": p[0], "B": p[1],
            "dR_c": math.sqrt(max(cov[2, 2], 0)), "dW": math.sqrt(max(cov[3, 3], 0))}


def bands(cg_dir, H, lo=0.1, hi=0.9):
    t = read_table(os.path.join(cg_dir, "cg_fields.csv"))
    zs = np.unique(t["z"])
    out = []
    for z in zs:
        if not (lo * H <= z <= hi * H):
            continue
        m = (t["z"] == z) & (t["phi"] > 0.3)
        f = erf_fit(t["r"][m], t["omega"][m])
        if f:
            f["z"] = z
            out.append(f)
    return out, t


def inner_zone_granflow(run_dir, R_i, width, f, start, end):
    if h5py is None:
        return []
    series = []
    snaps = sorted(n for n in os.listdir(os.path.join(run_dir, "snapshots")) if n.endswith(".h5"))
    for name in snaps:
        with h5py.File(os.path.join(run_dir, "snapshots", name), "r") as h:
            t = float(h.attrs["shear_time"])
            if not (start <= t <= end):
                continue
            p = h["particles"]
            x = p["position"][()]
            v = p["mean_velocity"][()] if "mean_velocity" in p else p["velocity"][()]
            free = (p["flags"][()] & 1) == 0
        r = np.hypot(x[:, 0], x[:, 1])
        sel = free & (r > R_i) & (r < R_i + width)
        vt = (x[sel, 0] * v[sel, 1] - x[sel, 1] * v[sel, 0]) / r[sel]
        series.append((t, float(np.mean(vt / r[sel]) / (2 * math.pi * f))))
    return series


def inner_zone_lammps(run_dir, R_i, width, f, start, end, dt):
    series = []
    with open(os.path.join(run_dir, "particles.dump")) as fh:
        while True:
            line = fh.readline()
            if not line:
                break
            if not line.startswith("ITEM:"):
                continue
            item = line[5:].strip()
            if item.startswith("TIMESTEP"):
                step = int(fh.readline())
            elif item.startswith("NUMBER OF ATOMS"):
                n = int(fh.readline())
            elif item.startswith("ATOMS"):
                names = item.split()[1:]
                rows = np.loadtxt([fh.readline() for _ in range(n)], ndmin=2)
                t = step * dt
                if not (start <= t <= end):
                    continue
                col = {k: i for i, k in enumerate(names)}
                x, y = rows[:, col["x"]], rows[:, col["y"]]
                r = np.hypot(x, y)
                free = rows[:, col["type"]] == 1
                sel = free & (r > R_i) & (r < R_i + width)
                # the deck averages Cartesian velocities (fix ave/atom ... vx vy vz)
                vx, vy = rows[sel, col["f_mean_velocity[1]"]], rows[sel, col["f_mean_velocity[2]"]]
                vt = (x[sel] * vy - y[sel] * vx) / r[sel]
                series.append((t, float(np.mean(vt / r[sel]) / (2 * math.pi * f))))
    return series


def torque_granflow(run_dir, start, end):
    t = read_table(os.path.join(run_dir, "torque.csv"))
    m = (t["shear_time"] >= start) & (t["shear_time"] <= end)
    return t["torque_rotating_full_cell"][m]


def torque_lammps(run_dir, start, end, dt):
    rows = np.loadtxt(os.path.join(run_dir, "torque_lammps.txt"), comments="#", ndmin=2)
    t = rows[:, 0] * dt
    m = (t >= start) & (t <= end)
    return rows[m, 1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--granflow", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--start", type=float, default=1.0, help="shear time where averaging starts [s]")
    ap.add_argument("--end", type=float, default=1e30)
    ap.add_argument("--width", type=float, default=1.0, help="CG kernel width [mean diameters]")
    ap.add_argument("--inner-width", type=float, default=0.010, help="inner zone R_i..R_i+this [m]")
    ap.add_argument("--name", default="comparison",
                    help="output names: WORK/NAME.json, NAME.md, NAME.png")
    args = ap.parse_args()

    results = {}
    geometry = None
    for name in args.runs:
        run_dir = os.path.join(args.work, name)
        cg_dir = coarse_grain(args.granflow, run_dir, os.path.join(args.work, "cg", name),
                              args.start, args.end, args.width)
        with open(os.path.join(cg_dir, "cg_summary.json")) as f:
            cg = json.load(f)
        g = cg["geometry"]
        geometry = geometry or g
        rows, table = bands(cg_dir, g["H"])
        f = g["rotation_frequency"]
        if is_lammps(run_dir):
            dt = float(next(l.split()[1] for l in open(os.path.join(run_dir, "in.granflow"))
                            if l.startswith("timestep")))
            inner = inner_zone_lammps(run_dir, g["R_i"], args.inner_width, f, args.start, args.end, dt)
            torque = torque_lammps(run_dir, args.start, args.end, dt)
            angle = 360.0
        else:
            inner = inner_zone_granflow(run_dir, g["R_i"], args.inner_width, f, args.start, args.end)
            torque = torque_granflow(run_dir, args.start, args.end)
            with open(os.path.join(run_dir, "summary.json")) as fh:
                json.load(fh)
            angle = cg["geometry"]["wedge_angle_deg"]
        iz = np.array([v for _, v in inner]) if inner else np.array([np.nan])
        results[name] = {
            "wedge_angle_deg": angle,
            "snapshots": cg["snapshots_averaged"],
            "velocity": cg.get("velocity", "instantaneous"),
            "bands": rows,
            "torque_mean": float(np.mean(torque)),
            "torque_std": float(np.std(torque)),
            "torque_samples": int(len(torque)),
            "inner_zone_mean": float(np.mean(iz)),
            "inner_zone_max": float(np.max(np.abs(iz))),
            "inner_zone_series": inner,
            "profiles": {},
        }
        zs = np.unique(table["z"])
        for frac in (0.25, 0.5, 0.75):
            z = zs[np.argmin(np.abs(zs - frac * g["H"]))]
            m = table["z"] == z
            results[name]["profiles"]["%.2f" % frac] = {
                "z": float(z), "r": table["r"][m].tolist(), "omega": table["omega"][m].tolist()}

    ref = args.runs[0]
    ref_rows = {round(b["z"], 9): b for b in results[ref]["bands"]}
    for name in args.runs:
        res = results[name]
        d_rc, d_w = [], []
        for b in res["bands"]:
            rb = ref_rows.get(round(b["z"], 9))
            if rb:
                d_rc.append(abs(b["R_c"] - rb["R_c"]))
                d_w.append(b["W"] / rb["W"] - 1)
        res["vs_reference"] = {
            "max_abs_dR_c_m": float(max(d_rc)) if d_rc else float("nan"),
            "mean_rel_dW": float(np.mean(d_w)) if d_w else float("nan"),
            "max_abs_rel_dW": float(np.max(np.abs(d_w))) if d_w else float("nan"),
            "torque_ratio": res["torque_mean"] / results[ref]["torque_mean"],
            "heights": len(d_rc),
        }
        v = res["vs_reference"]
        res["targets"] = {
            "dR_c_le_1mm": bool(v["max_abs_dR_c_m"] <= 1e-3),
            "W_within_15pct": bool(v["max_abs_rel_dW"] <= 0.15),
            "torque_within_10pct": bool(abs(v["torque_ratio"] - 1) <= 0.10),
            "inner_zone_le_0.03": bool(abs(res["inner_zone_mean"]) <= 0.03),
        }

    out = os.path.join(args.work, args.name)
    with open(out + ".json.tmp", "w") as f:
        json.dump({"reference": ref, "start_s": args.start, "runs": results}, f, indent=1)
    os.replace(out + ".json.tmp", out + ".json")

    lines = ["| run | wedge [deg] | max abs dR_c [mm] | W / W_ref - 1 (mean, max abs) | torque [N m] (std) | "
             "torque / ref | inner zone omega/Omega (mean, max) | targets met |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name in args.runs:
        r = results[name]
        v = r["vs_reference"]
        met = sum(r["targets"].values())
        lines.append("| %s | %g | %.2f | %+.3f, %.3f | %.4g (%.2g) | %.3f | %+.3f, %.3f | %d/4 |" % (
            name, r["wedge_angle_deg"], 1e3 * v["max_abs_dR_c_m"], v["mean_rel_dW"], v["max_abs_rel_dW"],
            r["torque_mean"], r["torque_std"], v["torque_ratio"], r["inner_zone_mean"], r["inner_zone_max"], met))
    lines.append("")
    lines.append("R_c(z) / W(z) [mm] per run:")
    lines.append("")
    zs = sorted(ref_rows)
    lines.append("| z [mm] | " + " | ".join(args.runs) + " |")
    lines.append("| --- |" + " --- |" * len(args.runs))
    for z in zs:
        cells = []
        for name in args.runs:
            b = next((b for b in results[name]["bands"] if abs(b["z"] - z) < 1e-9), None)
            cells.append("%.2f / %.2f" % (1e3 * b["R_c"], 1e3 * b["W"]) if b else "-")
        lines.append("| %.2f | " % (1e3 * z) + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    with open(out + ".md.tmp", "w") as f:
        f.write(text)
    os.replace(out + ".md.tmp", out + ".md")
    print(text)

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("compare_dem_runs: matplotlib missing, no figure", file=sys.stderr)
        return
    fig, ax = plt.subplots(2, 3, figsize=(15, 8.5))
    for k, frac in enumerate(("0.25", "0.50", "0.75")):
        for name in args.runs:
            p = results[name]["profiles"][frac]
            ax[0, k].plot(1e3 * np.array(p["r"]), p["omega"], label=name)
        ax[0, k].set_title("omega/Omega at z = %.1f mm" % (1e3 * results[ref]["profiles"][frac]["z"]))
        ax[0, k].set_xlabel("r [mm]")
        ax[0, k].axvline(1e3 * geometry["R_s"], color="grey", lw=0.5)
    ax[0, 0].legend(fontsize=8)
    for name in args.runs:
        b = results[name]["bands"]
        z = 1e3 * np.array([x["z"] for x in b])
        ax[1, 0].plot(1e3 * np.array([x["R_c"] for x in b]), z, "o-", ms=3, label=name)
        ax[1, 1].plot(1e3 * np.array([x["W"] for x in b]), z, "o-", ms=3, label=name)
        s = results[name]["inner_zone_series"]
        if s:
            ax[1, 2].plot([t for t, _ in s], [v for _, v in s], label=name)
    ax[1, 0].set_xlabel("R_c [mm]")
    ax[1, 0].set_ylabel("z [mm]")
    ax[1, 1].set_xlabel("W [mm]")
    ax[1, 2].set_xlabel("shear time [s]")
    ax[1, 2].set_ylabel("inner zone omega/Omega")
    ax[1, 1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + ".tmp.png", dpi=110)
    os.replace(out + ".tmp.png", out + ".png")


if __name__ == "__main__":
    main()
