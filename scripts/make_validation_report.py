#!/usr/bin/env python3
"""Build docs/validation.md and its figures from granflow runs.

Every number in the report is read from the run outputs; every figure states the command that
made it. Runs go to --work (default output/validation); existing results are reused with
--reuse. DEM comparisons are included when DEM calibration directories are given.

    /usr/bin/python3 scripts/make_validation_report.py [--granflow build/granflow]
        [--dem-dry DIR] [--dem-wet DIR] [--levels 4] [--reuse]
"""
import argparse
import csv
import json
import math
import os
import shlex
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
R_S = 0.085  # split radius of the thesis cell [m]


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if line.strip() and not line.startswith("#")]
    out = []
    for row in csv.DictReader(rows):
        parsed = {}
        for k, v in row.items():
            try:
                parsed[k] = float(v)
            except (TypeError, ValueError):
                parsed[k] = v
        out.append(parsed)
    return out


class Report:
    def __init__(self, args):
        self.args = args
        # Relative to the repository root (runs start there): the report names no machine paths.
        self.work = os.path.relpath(os.path.abspath(args.work), ROOT)
        self.figures = os.path.join(ROOT, "docs", "figures")
        os.makedirs(os.path.join(ROOT, self.work), exist_ok=True)
        os.makedirs(self.figures, exist_ok=True)
        self.lines = []

    def run(self, argv, output_marker):
        """Run granflow unless --reuse and output_marker exists; return the shell command."""
        command = " ".join(shlex.quote(a) for a in ["granflow"] + argv)
        if not (self.args.reuse and os.path.exists(os.path.join(ROOT, output_marker))):
            print("running:", command, flush=True)
            subprocess.run([self.args.granflow] + argv, cwd=ROOT, check=True,
                           stdout=subprocess.DEVNULL)
        return command

    def figure(self, fig, name, command):
        path = os.path.join(self.figures, name)
        fig.tight_layout()
        fig.savefig(path + ".tmp.png", dpi=110)
        os.replace(path + ".tmp.png", path)
        plt.close(fig)
        self.lines += [f"![{name}](figures/{name})", "", f"*Made by:* `{command}`", ""]

    def out(self, *text):
        self.lines += list(text)

    # -- sections -------------------------------------------------------------------------------
    def default_case(self):
        d = os.path.join(self.work, "dry")
        cmd = self.run(["solve", "parameter_files/split_bottom_dry.prm", "--set",
                        f"Output/Directory={d}"], os.path.join(d, "summary.json"))
        s = json.load(open(os.path.join(ROOT, d, "summary.json")))
        band = read_csv(os.path.join(ROOT, d, "shear_band.csv"))
        w = os.path.join(self.work, "wet")
        cmd_w = self.run(["solve", "parameter_files/split_bottom_wet.prm", "--set",
                          f"Output/Directory={w}"], os.path.join(w, "summary.json"))
        band_w = read_csv(os.path.join(ROOT, w, "shear_band.csv"))
        sw = json.load(open(os.path.join(ROOT, w, "summary.json")))
        H = band[-1]["z"]
        mid = min(band, key=lambda r: abs(r["z"] - H / 2))
        mid_w = min(band_w, key=lambda r: abs(r["z"] - H / 2))
        self.out("## The thesis cell, dry and wet", "",
                 "| case | R_c(H/2) [mm] | W(H/2) [mm] | R_c(H) [mm] | W(H) [mm] | torque [N m] "
                 "| torque imbalance | Newton steps | DoFs | wall time [s] |",
                 "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for name, b, m, su in (("dry", band, mid, s), ("wet (sigma = 0.02 N/m)", band_w, mid_w, sw)):
            self.out(f"| {name} | {m['R_c'] * 1e3:.2f} | {m['W'] * 1e3:.2f} | "
                     f"{b[-1]['R_c'] * 1e3:.2f} | {b[-1]['W'] * 1e3:.2f} | "
                     f"{su['torque_rotating_Nm']:.4g} | {su.get('torque_relative_imbalance', float('nan')):.1e} | "
                     f"{su['newton_iterations']} | {su['n_dofs']} | {su['wall_time_s']:.1f} |")
        self.out("")
        fig, ax = plt.subplots(1, 2, figsize=(9, 4))
        for b, label in ((band, "dry"), (band_w, "wet")):
            z = [r["z"] * 1e3 for r in b]
            ax[0].plot([r["R_c"] * 1e3 for r in b], z, label=label)
            ax[1].plot([r["W"] * 1e3 for r in b], z, label=label)
        ax[0].set_xlabel("R_c [mm]")
        ax[1].set_xlabel("W [mm]")
        for a in ax:
            a.set_ylabel("z [mm]")
            a.legend()
        self.figure(fig, "bands_dry_wet.png", cmd + " ; " + cmd_w)

    def refinement(self):
        d = os.path.join(self.work, "refinement")
        cmd = self.run(["refine", "parameter_files/refinement_study.prm", "--levels",
                        str(self.args.levels), "--set", f"Output/Directory={d}"],
                       os.path.join(d, "refinement.csv"))
        rows = read_csv(os.path.join(ROOT, d, "refinement.csv"))
        cols = list(rows[0].keys())
        self.out("## Mesh refinement of the dry cell", "",
                 "| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols))
        for r in rows:
            self.out("| " + " | ".join(f"{r[c]:.5g}" if isinstance(r[c], float) else str(r[c])
                                       for c in cols) + " |")
        self.out("")
        fig, ax = plt.subplots(1, 3, figsize=(12, 3.8))
        h = [r["h_min"] * 1e3 for r in rows]
        ax[0].plot(h, [r["torque"] for r in rows], "o-")
        ax[0].set_ylabel("torque [N m]")
        for key, label in (("R_c_half", "R_c(H/2)"), ("R_c_surface", "R_c(H)")):
            if key in rows[0]:
                ax[1].plot(h, [r[key] * 1e3 for r in rows], "o-", label=label)
        ax[1].set_ylabel("R_c [mm]")
        ax[1].legend()
        for key, label in (("W_half", "W(H/2)"), ("W_surface", "W(H)")):
            if key in rows[0]:
                ax[2].plot(h, [r[key] * 1e3 for r in rows], "o-", label=label)
        ax[2].set_ylabel("W [mm]")
        ax[2].legend()
        for a in ax:
            a.set_xscale("log")
            a.set_xlabel("h_min [mm]")
        self.figure(fig, "refinement.png", cmd)

    def filling_height(self):
        d = os.path.join(self.work, "sweep_filling_height")
        values = "0.013,0.018,0.023,0.028,0.032,0.038,0.044,0.050"
        cmd = self.run(["sweep", "parameter_files/sweep_filling_height.prm", "--param",
                        "Geometry/Filling height", "--values", values, "--out", d],
                       os.path.join(d, "sweep.csv"))
        rows = [r for r in read_csv(os.path.join(ROOT, d, "sweep.csv")) if r["converged"] == 1.0]
        exp = read_csv(os.path.join(ROOT, "tests", "ptv", "data", "experiment_surface_bands.csv"))
        exp = [r for r in exp if str(r["series"]).startswith("filling_height")]
        self.out("## Surface band centre vs filling height", "",
                 "Fenistein & van Hecke's law (R_s - R_c)/R_s = (H/R_s)^(5/2) and the measured "
                 "Table 7.1 bands (glass beads, d = 1.7 mm) against the continuum surface band.",
                 "", "| H [mm] | R_c continuum [mm] | R_c 5/2 law [mm] | difference [mm] | "
                 "W continuum [mm] |", "| --- | --- | --- | --- | --- |")
        for r in rows:
            H = r["value"]
            law = R_S * (1 - (H / R_S) ** 2.5)
            self.out(f"| {H * 1e3:.0f} | {r['R_c_surface'] * 1e3:.2f} | {law * 1e3:.2f} | "
                     f"{(r['R_c_surface'] - law) * 1e3:+.2f} | {r['W_surface'] * 1e3:.2f} |")
        self.out("")
        # Table 7.1 against the continuum, interpolated to the measured filling heights.
        diffs = []
        for e in exp:
            H_e = e["H_mm"] * 1e-3
            for a, b in zip(rows, rows[1:]):
                if a["value"] <= H_e <= b["value"]:
                    t = (H_e - a["value"]) / (b["value"] - a["value"])
                    rc = a["R_c_surface"] + t * (b["R_c_surface"] - a["R_c_surface"])
                    w = a["W_surface"] + t * (b["W_surface"] - a["W_surface"])
                    diffs.append((e["H_mm"], rc * 1e3 - e["R_c_mm"], w * 1e3 - e["W_mm"]))
        if diffs:
            mean_dr = sum(abs(d[1]) for d in diffs) / len(diffs)
            mean_dw = sum(d[2] for d in diffs) / len(diffs)
            self.out(f"Against the {len(diffs)} Table 7.1 measurements (d = 1.7 mm glass beads, "
                     f"f = 0.03 rev/s): mean |R_c continuum - R_c measured| = {mean_dr:.2f} mm, "
                     f"mean W continuum - W measured = {mean_dw:+.2f} mm. The measured centres lie "
                     "inside the 5/2 law in this cell, the continuum follows the law.", "")
        if len(rows) >= 2:
            Hs = [math.log(r["value"]) for r in rows]
            Ws = [math.log(r["W_surface"]) for r in rows]
            n = len(Hs)
            mh, mw = sum(Hs) / n, sum(Ws) / n
            slope = sum((a - mh) * (b - mw) for a, b in zip(Hs, Ws)) / sum((a - mh) ** 2 for a in Hs)
            self.out(f"Surface width power law of the local rheology: W ~ H^{slope:.2f} "
                     "(experiments: H^(2/3)).", "")
        fig, ax = plt.subplots(1, 2, figsize=(9, 4))
        H = [r["value"] * 1e3 for r in rows]
        ax[0].plot(H, [r["R_c_surface"] * 1e3 for r in rows], "o-", label="continuum")
        hh = [13 + i for i in range(38)]
        ax[0].plot(hh, [R_S * 1e3 * (1 - (x / 85.0) ** 2.5) for x in hh], "--", label="5/2 law")
        ax[0].plot([r["H_mm"] for r in exp], [r["R_c_mm"] for r in exp], "s", label="Table 7.1")
        ax[0].set_xlabel("H [mm]")
        ax[0].set_ylabel("surface R_c [mm]")
        ax[0].legend()
        ax[1].loglog(H, [r["W_surface"] * 1e3 for r in rows], "o-", label="continuum")
        ax[1].loglog([r["H_mm"] for r in exp], [r["W_mm"] for r in exp], "s", label="Table 7.1")
        ax[1].set_xlabel("H [mm]")
        ax[1].set_ylabel("surface W [mm]")
        ax[1].legend()
        self.figure(fig, "filling_height.png", cmd)

    def rotation_rate(self):
        d = os.path.join(self.work, "sweep_rotation_rate")
        values = "0.01,0.03,0.07,0.19,0.50"
        cmd = self.run(["sweep", "parameter_files/sweep_rotation_rate.prm", "--param",
                        "Operating conditions/Rotation frequency", "--values", values, "--out", d],
                       os.path.join(d, "sweep.csv"))
        rows = read_csv(os.path.join(ROOT, d, "sweep.csv"))
        exp = read_csv(os.path.join(ROOT, "tests", "ptv", "data", "experiment_surface_bands.csv"))
        exp = {round(r["f_rev_per_s"], 3): r for r in exp if r["series"] == "rotation_rate"}
        self.out("## Rotation rate (H = 36 mm) against Table 7.2", "",
                 "| f [rev/s] | converged | R_c(H) [mm] | W(H) [mm] | R_c Table 7.2 [mm] | "
                 "W Table 7.2 [mm] | torque [N m] |", "| --- | --- | --- | --- | --- | --- | --- |")
        for r in rows:
            e = exp.get(round(r["value"], 3))
            self.out(f"| {r['value']:.2f} | {int(r['converged'])} | {r['R_c_surface'] * 1e3:.2f} | "
                     f"{r['W_surface'] * 1e3:.2f} | {e['R_c_mm'] if e else '-'} | "
                     f"{e['W_mm'] if e else '-'} | {r['torque_rotating_Nm']:.4g} |")
        self.out("", f"*Made by:* `{cmd}`", "")

    def cohesion(self):
        d = os.path.join(self.work, "sweep_surface_tension")
        values = "0,0.01,0.02,0.04,0.06,0.10,0.20,0.30,0.40,0.50"
        cmd = self.run(["sweep", "parameter_files/sweep_surface_tension.prm", "--param",
                        "Rheology/Material/Surface tension", "--values", values, "--out", d],
                       os.path.join(d, "sweep.csv"))
        rows = read_csv(os.path.join(ROOT, d, "sweep.csv"))
        # Global Bond number Bo_g = f_max/(p_mean d^2), p_mean = rho_p phi g H / 2 (Eq. 2.19)
        d_p, rho, phi, g, H, theta = 2.2e-3, 2000.0, 0.6, 9.81, 0.040, math.radians(20)
        p_mean = rho * phi * g * H / 2
        self.out("## Cohesion: surface tension sweep", "",
                 "| sigma [N/m] | Bo_g | converged | R_c(H) [mm] | W(H) [mm] | R_c(H/2) [mm] | "
                 "W(H/2) [mm] | torque [N m] |", "| --- | --- | --- | --- | --- | --- | --- | --- |")
        good = []
        for r in rows:
            bo = math.pi * d_p * r["value"] * math.cos(theta) / (p_mean * d_p ** 2)
            if r["converged"] == 1.0:
                good.append((bo, r))
            self.out(f"| {r['value']:.2f} | {bo:.2f} | {int(r['converged'])} | "
                     f"{r['R_c_surface'] * 1e3:.2f} | {r['W_surface'] * 1e3:.2f} | "
                     f"{r['R_c_half'] * 1e3:.2f} | {r['W_half'] * 1e3:.2f} | "
                     f"{r['torque_rotating_Nm']:.4g} |")
        self.out("")
        fig, ax = plt.subplots(1, 2, figsize=(9, 4))
        bo = [b for b, _ in good]
        ax[0].plot(bo, [r["R_c_surface"] * 1e3 for _, r in good], "o-", label="z = H")
        ax[0].plot(bo, [r["R_c_half"] * 1e3 for _, r in good], "s-", label="z = H/2")
        ax[1].plot(bo, [r["W_surface"] * 1e3 for _, r in good], "o-", label="z = H")
        ax[1].plot(bo, [r["W_half"] * 1e3 for _, r in good], "s-", label="z = H/2")
        ax[0].set_ylabel("R_c [mm]")
        ax[1].set_ylabel("W [mm]")
        for a in ax:
            a.set_xlabel("global Bond number Bo_g")
            a.legend()
        self.figure(fig, "cohesion.png", cmd)

    def dem(self, label, dem_dir, continuum):
        d = os.path.join(self.work, f"compare_{label}")
        cmd = self.run(["compare", "--continuum", os.path.join(self.work, continuum), "--dem",
                        dem_dir, "--out", d], os.path.join(d, "comparison.json"))
        s = json.load(open(os.path.join(ROOT, d, "comparison.json")))
        self.out(f"## Continuum vs DEM ({label})", "",
                 f"- heights in common: {s['n_common_heights']}",
                 f"- max |dR_c| = {s['max_abs_dR_c_m'] * 1e3:.2f} mm, "
                 f"RMS |dR_c| = {s['rms_dR_c_m'] * 1e3:.2f} mm",
                 f"- mean relative width error = {s['mean_relative_width_error']:.3f}",
                 f"- torque continuum / DEM = {s['torque_ratio_continuum_over_dem']}", "")
        png = os.path.join(ROOT, d, "comparison.png")
        if os.path.exists(png):
            shutil.copyfile(png, os.path.join(self.figures, f"comparison_{label}.png"))
            self.lines += [f"![comparison {label}](figures/comparison_{label}.png)", "",
                           f"*Made by:* `{cmd}`", ""]

    def dem_fast(self, calibration_dir, run_dir):
        """Continuum solve of the fast DEM calibration cell (R_i = 30 mm, H = 30 mm, 0.2 rev/s)
        against the DEM band of that run; torques as magnitudes (full-cell equivalents)."""
        c = os.path.join(self.work, "fast_cell_continuum")
        cmd_c = self.run(["solve", "parameter_files/split_bottom_dry.prm",
                          "--set", "Geometry/Inner radius=0.030",
                          "--set", "Geometry/Filling height=0.030",
                          "--set", "Operating conditions/Rotation frequency=0.2",
                          "--set", f"Output/Directory={c}"], os.path.join(c, "summary.json"))
        d = os.path.join(self.work, "compare_fast_cell")
        cal = os.path.relpath(os.path.abspath(calibration_dir), ROOT)
        cmd = self.run(["compare", "--continuum", c, "--dem", cal, "--out", d],
                       os.path.join(d, "comparison.json"))
        s = json.load(open(os.path.join(ROOT, d, "comparison.json")))
        su = json.load(open(os.path.join(ROOT, c, "summary.json")))
        torque_dem = float("nan")
        if run_dir:
            rows = read_csv(os.path.join(run_dir, "torque.csv"))
            t_end = rows[-1]["shear_time"]
            late = [abs(r["torque_rotating_full_cell"]) for r in rows
                    if r["shear_time"] >= 0.5 * t_end]
            torque_dem = sum(late) / len(late)
        rows = read_csv(os.path.join(ROOT, d, "comparison.csv"))
        self.out("## Continuum vs DEM (dry, the fast calibration cell)", "",
                 "The DEM calibration cell (R_i = 30 mm, R_s = 85 mm, R_o = 110 mm, H = 30 mm, "
                 "0.2 rev/s, 15 deg wedge, thesis material; `parameter_files/"
                 "dem_split_bottom_calibration_fast.prm`, then `cg_fast.prm`, `calibrate_fast.prm`) "
                 "and the continuum solve of the same cell with the thesis coefficients.", "",
                 f"- heights in common: {s['n_common_heights']}",
                 f"- max |dR_c| = {s['max_abs_dR_c_m'] * 1e3:.2f} mm, "
                 f"RMS |dR_c| = {s['rms_dR_c_m'] * 1e3:.2f} mm",
                 f"- mean relative width error |W_c - W_DEM| / W_DEM = "
                 f"{s['mean_relative_width_error']:.3f}",
                 f"- torque (full cell, magnitude): continuum {abs(su['torque_rotating_Nm']):.4f} N m, "
                 f"DEM {torque_dem:.4f} N m (mean over the second half of the shear), ratio "
                 f"{abs(su['torque_rotating_Nm']) / torque_dem:.2f}", "",
                 "| z [mm] | R_c continuum [mm] | R_c DEM [mm] | W continuum [mm] | W DEM [mm] |",
                 "| --- | --- | --- | --- | --- |")
        for k in range(0, len(rows), max(1, len(rows) // 6)):
            r = rows[k]
            self.out(f"| {r['z'] * 1e3:.1f} | {r['R_c_continuum'] * 1e3:.2f} | "
                     f"{r['R_c_dem'] * 1e3:.2f} | {r['W_continuum'] * 1e3:.2f} | "
                     f"{r['W_dem'] * 1e3:.2f} |")
        self.out("")
        png = os.path.join(ROOT, d, "comparison.png")
        if os.path.exists(png):
            shutil.copyfile(png, os.path.join(self.figures, "comparison_fast_cell.png"))
            self.lines += ["![comparison fast cell](figures/comparison_fast_cell.png)", "",
                           f"*Made by:* `{cmd_c}` ; `{cmd}`", ""]

    def write(self):
        text = ["# Validation", "",
                "Built by `scripts/make_validation_report.py` from the runs it lists; numbers come "
                "from the run outputs. Verification of the discretisation (Couette flow, "
                "manufactured solutions, Jacobian checks) is asserted by the test suite "
                "(`ctest -L solver`).", ""] + self.lines
        path = os.path.join(ROOT, "docs", "validation.md")
        with open(path + ".tmp", "w") as f:
            f.write("\n".join(text) + "\n")
        os.replace(path + ".tmp", path)
        print("wrote", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--granflow", default=os.path.join(ROOT, "build", "granflow"))
    parser.add_argument("--work", default=os.path.join(ROOT, "output", "validation"),
                        help="run directory (default output/validation)")
    parser.add_argument("--levels", type=int, default=4)
    parser.add_argument("--dem-dry", help="granflow calibrate output directory of a dry DEM run")
    parser.add_argument("--dem-wet", help="granflow calibrate output directory of a wet DEM run")
    parser.add_argument("--dem-fast", help="granflow calibrate output directory of the fast "
                        "calibration DEM run (calibrate_fast.prm)")
    parser.add_argument("--dem-fast-run", help="its granflow dem output directory (torque.csv)")
    parser.add_argument("--reuse", action="store_true", help="reuse existing run outputs")
    parser.add_argument("--skip", default="", help="comma-separated sections to skip")
    args = parser.parse_args()
    report = Report(args)
    skip = set(args.skip.split(","))
    for name, section in (("default", report.default_case), ("refinement", report.refinement),
                          ("filling_height", report.filling_height),
                          ("rotation_rate", report.rotation_rate),
                          ("cohesion", report.cohesion)):
        if name not in skip:
            section()
    if args.dem_fast:
        report.dem_fast(args.dem_fast, args.dem_fast_run)
    if args.dem_dry:
        report.dem("dry", args.dem_dry, "dry")
    if args.dem_wet:
        report.dem("wet", args.dem_wet, "wet")
    report.write()
    return 0


if __name__ == "__main__":
    sys.exit(main())
