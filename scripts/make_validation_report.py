#!/usr/bin/env python3
"""Build docs/validation.md and its figures from granflow runs.

Every number in the report is read from the run outputs; every figure states the command that
made it. Runs go to --work (default output/validation); existing results are reused with
--reuse. DEM comparisons are included when DEM calibration directories are given.

    /usr/bin/python3 scripts/make_validation_report.py [--granflow build/granflow]
        [--solver-test build/tests/solver/solver_test] [--levels 4] [--reuse] [--skip A,B]
        [--dem-fast DIR --dem-fast-run DIR] [--dem-fast-wet DIR --dem-fast-wet-run DIR]

Sections (names for --skip): verification, default, refinement, filling_height, nonlocal,
rotation_rate, cohesion; the DEM comparisons follow when their directories are given.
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


def experiment_surface_bands():
    """The measured surface bands of Tables 7.1 and 7.2 (tests/ptv/data)."""
    return read_csv(os.path.join(ROOT, "tests", "ptv", "data", "experiment_surface_bands.csv"))


class Report:
    def __init__(self, args):
        self.args = args
        # Relative to the repository root (runs start there): the report names no machine paths.
        self.work = os.path.relpath(os.path.abspath(args.work), ROOT)
        self.figures = os.path.join(ROOT, "docs", "figures")
        os.makedirs(os.path.join(ROOT, self.work), exist_ok=True)
        os.makedirs(self.figures, exist_ok=True)
        self.lines = []
        self.dem_summaries = {}
        self.verification_orders = {}
        self.nonlocal_numbers = {}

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
    def verification(self):
        """Couette and manufactured-solution convergence: the solver tests record their errors
        (tests/solver/solver_test.cc, write_convergence) in $GRANFLOW_CONVERGENCE_DIR."""
        d = os.path.join(self.work, "verification")
        tests = ("SwirlSolver.CouetteConvergesWithThirdOrder:"
                 "SwirlSolver.ManufacturedVariableViscosityConverges:"
                 "FullSolver.ManufacturedSolutionConverges")
        # The command as run from a build directory named build/ (the default --solver-test).
        command = f"GRANFLOW_CONVERGENCE_DIR={d} build/tests/solver/solver_test --gtest_filter={tests}"
        marker = os.path.join(ROOT, d, "convergence_mms_full.csv")
        if not (self.args.reuse and os.path.exists(marker)):
            print("running:", command, flush=True)
            subprocess.run([self.args.solver_test, f"--gtest_filter={tests}"], cwd=ROOT,
                           check=True, stdout=subprocess.DEVNULL,
                           env=dict(os.environ, GRANFLOW_CONVERGENCE_DIR=os.path.join(ROOT, d)))
        # (file, title, ((column, label, reference order, what the reference is), ...))
        studies = (("couette", "Couette flow (swirl, Q2, constant viscosity)",
                    (("velocity_L2", "u_theta L2", 3, "3 (Q2)"),
                     ("torque", "torque (relative)", 3, ">= 3 (asserted)"))),
                   ("mms_swirl", "manufactured swirl (Q2, eta = 1 + r + z)",
                    (("velocity_L2", "u_theta L2", 3, "3 (Q2)"),)),
                   ("mms_full", "manufactured full mode (Taylor-Hood Q2-Q1, inertia, eta = 1 + r z)",
                    (("velocity_L2", "velocity L2", 3, "3 (Q2)"),
                     ("pressure_L2", "pressure L2", 2, "2 (Q1)"))))
        self.out("## Verification: Couette flow and manufactured solutions", "",
                 "Uniform meshes of the dimensionless cell [1, 2] x [0, 1] (h = radial cell size); "
                 "errors against the exact solutions, observed order log2(e_{h}/e_{h/2}) of the "
                 "finest pair. The tests assert velocity orders >= 2.8 (Q2), pressure >= 1.8 (Q1), "
                 "torque >= 3.", "",
                 "| case | quantity | h coarsest | error coarsest | h finest | error finest | "
                 "observed order (finest pair) | reference |",
                 "| --- | --- | --- | --- | --- | --- | --- | --- |")
        fig, ax = plt.subplots(1, 3, figsize=(13, 4))
        for a, (name, title, quantities) in zip(ax, studies):
            rows = read_csv(os.path.join(ROOT, d, f"convergence_{name}.csv"))
            h = [r["h"] for r in rows]
            for key, label, expected, reference in quantities:
                e = [r[f"{key}_error"] for r in rows]
                rate = rows[-1][f"{key}_order"]
                self.verification_orders[f"{name}_{key}"] = rate
                self.out(f"| {title} | {label} | {h[0]:.4g} | {e[0]:.3e} | {h[-1]:.4g} | "
                         f"{e[-1]:.3e} | {rate:.2f} | {reference} |")
                a.loglog(h, e, "o-", label=f"{label}: order {rate:.2f}")
                a.loglog(h, [e[-1] * (x / h[-1]) ** expected for x in h], "k:", lw=0.8)
            a.set_title(title, fontsize=9)
            a.set_xlabel("h")
            a.set_ylabel("error")
            a.legend(fontsize=8)
        self.out("", "Dotted lines: the reference slopes.", "")
        self.figure(fig, "verification.png", command)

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

    def sweep(self, name, parameter, values):
        """granflow sweep of parameter_files/sweep_NAME.prm over values (comma separated) into
        WORK/sweep_NAME: the command and the rows of its sweep.csv."""
        d = os.path.join(self.work, "sweep_" + name)
        cmd = self.run(["sweep", f"parameter_files/sweep_{name}.prm", "--param", parameter,
                        "--values", values, "--out", d], os.path.join(d, "sweep.csv"))
        return cmd, read_csv(os.path.join(ROOT, d, "sweep.csv"))

    def filling_height(self):
        cmd, rows = self.sweep("filling_height", "Geometry/Filling height",
                               "0.013,0.018,0.023,0.028,0.032,0.038,0.044,0.050")
        rows = [r for r in rows if r["converged"] == 1.0]
        exp = [r for r in experiment_surface_bands()
               if str(r["series"]).startswith("filling_height")]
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
        cmd, rows = self.sweep("rotation_rate", "Operating conditions/Rotation frequency",
                               "0.01,0.03,0.07,0.19,0.50")
        exp = {round(r["f_rev_per_s"], 3): r for r in experiment_surface_bands()
               if r["series"] == "rotation_rate"}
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
        cmd, rows = self.sweep("surface_tension", "Rheology/Material/Surface tension",
                               "0,0.01,0.02,0.04,0.06,0.10,0.20,0.30,0.40,0.50")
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

    def dem_fast(self, calibration_dir, run_dir, wet=False):
        """Continuum solve of the fast DEM calibration cell (R_i = 30 mm, H = 30 mm, 0.2 rev/s)
        against the DEM band of that run (dry, or wet with sigma = 0.2 N/m liquid bridges);
        torques as magnitudes (full-cell equivalents). Returns the comparison summary."""
        label = "wet" if wet else "dry"
        tag = "fast_cell_wet" if wet else "fast_cell"
        c = os.path.join(self.work, f"{tag}_continuum")
        prm = "parameter_files/split_bottom_wet.prm" if wet else "parameter_files/split_bottom_dry.prm"
        sets = ["Geometry/Inner radius=0.030", "Geometry/Filling height=0.030",
                "Operating conditions/Rotation frequency=0.2"]
        if wet:
            sets.append(f"Rheology/Material/Surface tension={self.args.wet_surface_tension:g}")
        argv = ["solve", prm]
        for entry in sets + [f"Output/Directory={c}"]:
            argv += ["--set", entry]
        cmd_c = self.run(argv, os.path.join(c, "summary.json"))
        d = os.path.join(self.work, f"compare_{tag}")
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
            s["torque_dem_Nm"] = torque_dem
            s["dem_shear_time_s"] = t_end
        s["torque_continuum_Nm"] = abs(su["torque_rotating_Nm"])
        dem_run = ("dem_split_bottom_calibration_fast_wet.prm` (Willett bridges, V_b = 75 nl, "
                   f"sigma = {self.args.wet_surface_tension:g} N/m, theta = 20 deg), then "
                   "`cg_fast_wet.prm`, `calibrate_fast_wet.prm`" if wet else
                   "dem_split_bottom_calibration_fast.prm`, then `cg_fast.prm`, `calibrate_fast.prm`")
        continuum = (f"`split_bottom_wet.prm` with sigma = {self.args.wet_surface_tension:g} N/m "
                     "(the generalized law with f_c, Eq. 2.21)" if wet else
                     "`split_bottom_dry.prm` (thesis coefficients)")
        rows = read_csv(os.path.join(ROOT, d, "comparison.csv"))
        # Does the DEM shear in a band? omega of the innermost 10 mm against the outer rate.
        prof = os.path.join(ROOT, cal, "dem_omega_profiles.csv")
        inner_note = []
        if os.path.exists(prof):
            p = read_csv(prof)
            omega_o = 2 * math.pi * 0.2
            r_min = min(r["r"] for r in p)
            z_mid = sorted(set(r["z"] for r in p))[len(set(r["z"] for r in p)) // 2]
            inner = [r["omega"] for r in p if r["z"] == z_mid and r["r"] < r_min + 0.010]
            if inner:
                ratio = sum(inner) / len(inner) / omega_o
                s["dem_inner_omega_ratio"] = ratio
                inner_note = [f"- DEM material within 10 mm of the inner wall at z = {z_mid * 1e3:.1f} mm "
                              f"rotates at {ratio:.2f} of the outer rate 2 pi f"
                              + (" (no split-bottom band: the inner material co-rotates, so the erf "
                                 "fit describes a partial step and the band numbers below are not a "
                                 "like-for-like comparison)" if ratio > 0.2 else " (static inner "
                                                                                 "region, a split-bottom band)")]
        # the wedge the DEM run had (its parameters.prm), not today's parameter file's
        wedge_note = "DEM wedge"
        if run_dir and os.path.exists(os.path.join(run_dir, "parameters.prm")):
            for line in open(os.path.join(run_dir, "parameters.prm")):
                words = line.split()
                if words[:3] == ["set", "Wedge", "angle"] and len(words) >= 5:
                    wedge_note = words[4] + " deg wedge"
        self.out(f"## Continuum vs DEM ({label}, the fast calibration cell)", "",
                 "The DEM calibration cell (R_i = 30 mm, R_s = 85 mm, R_o = 110 mm, H = 30 mm, "
                 "0.2 rev/s, " + wedge_note + ", thesis material; `parameter_files/" + dem_run + ") "
                 "and the continuum solve of the same cell with " + continuum + ".", "",
                 f"- heights in common: {s['n_common_heights']}",
                 f"- max |dR_c| = {s['max_abs_dR_c_m'] * 1e3:.2f} mm, "
                 f"RMS |dR_c| = {s['rms_dR_c_m'] * 1e3:.2f} mm",
                 f"- mean relative width error |W_c - W_DEM| / W_DEM = "
                 f"{s['mean_relative_width_error']:.3f}",
                 f"- torque (full cell, magnitude): continuum {abs(su['torque_rotating_Nm']):.4f} N m, "
                 f"DEM {torque_dem:.4f} N m (mean over the second half of the "
                 f"{s.get('dem_shear_time_s', float('nan')):.1f} s of shear), ratio "
                 f"{abs(su['torque_rotating_Nm']) / torque_dem:.2f}", *inner_note, "",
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
            name = f"comparison_{tag}.png"
            shutil.copyfile(png, os.path.join(self.figures, name))
            self.lines += [f"![comparison {label} fast cell](figures/{name})", "",
                           "Panels: band centre R_c(z), width W(z) (DEM error bars: standard errors "
                           "of the erf fits), omega(r) at three heights (continuum: H/4, H/2, H; "
                           "DEM: the band rows nearest H/4, H/2 and the highest band row).", "",
                           f"*Made by:* `{cmd_c}` ; `{cmd}`", ""]
        self.dem_summaries[label] = s
        return s

    def dem_dry_vs_wet(self):
        """What cohesion does in each model: the shift of the fast-cell band from dry to wet."""
        if not {"dry", "wet"} <= set(self.dem_summaries):
            return
        c = {k: read_csv(os.path.join(ROOT, self.work, f"compare_{t}", "comparison.csv"))
             for k, t in (("dry", "fast_cell"), ("wet", "fast_cell_wet"))}
        self.out("## Dry to wet in the fast cell", "",
                 "Mean over the heights in common of each comparison (wet minus dry):", "",
                 "| source | mean R_c dry [mm] | mean R_c wet [mm] | shift [mm] | mean W dry [mm] | "
                 "mean W wet [mm] | change [mm] |", "| --- | --- | --- | --- | --- | --- | --- |")
        for src in ("continuum", "dem"):
            m = {k: (sum(r[f"R_c_{src}"] for r in v) / len(v) * 1e3,
                     sum(r[f"W_{src}"] for r in v) / len(v) * 1e3) for k, v in c.items()}
            self.out(f"| {'continuum' if src == 'continuum' else 'DEM'} | {m['dry'][0]:.2f} | "
                     f"{m['wet'][0]:.2f} | {m['wet'][0] - m['dry'][0]:+.2f} | {m['dry'][1]:.2f} | "
                     f"{m['wet'][1]:.2f} | {m['wet'][1] - m['dry'][1]:+.2f} |")
        self.out("")

    def nonlocal_sweep(self):
        """The NGF filling-height sweep of docs/nonlocal.md, made by scripts/plot_nonlocal_sweep.py
        (its table docs/figures/nonlocal_sweep.csv and figure); the report only reads them."""
        table = os.path.join(ROOT, "docs", "figures", "nonlocal_sweep.csv")
        d = os.path.join(self.work, "nonlocal_sweep")
        granflow = "granflow"
        cmd = f"/usr/bin/python3 scripts/plot_nonlocal_sweep.py --run {granflow} --work {d}"
        if not (self.args.reuse and os.path.exists(table)):
            print("running:", cmd, flush=True)
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_nonlocal_sweep.py"),
                            "--run", self.args.granflow, "--work", os.path.join(ROOT, d)],
                           cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        sys.path.insert(0, os.path.join(ROOT, "scripts"))
        import plot_nonlocal_sweep as nls  # noqa: E402  (power law and Table 7.1 of the sweep)
        rows = read_csv(table)
        pick = {m: sorted((r["H_mm"], r) for r in rows if r["model"] == m and r["d_mm"] == 2.2)
                for m in ("ngf", "local")}
        n = {m: nls.power_law([(h, r["W_surface_mm"]) for h, r in v])[0] for m, v in pick.items()}
        self.nonlocal_numbers = {"exponent_ngf": n["ngf"], "exponent_local": n["local"]}
        self.out("## Nonlocal fluidity: surface width vs filling height", "",
                 "Nonlocal granular fluidity (NGF, `split_bottom_nonlocal.prm`, glass-bead local "
                 "part, A = 0.48) and the local generalized law (`split_bottom_dry.prm`) in the "
                 "thesis cell (d = 2.2 mm, f = 0.01 rev/s); see docs/nonlocal.md.", "",
                 f"- least-squares power law W ~ H^n over H = {pick['ngf'][0][0]:.0f}.."
                 f"{pick['ngf'][-1][0]:.0f} mm: **NGF n = {n['ngf']:.2f}**, local generalized law "
                 f"n = {n['local']:.2f}; experiments (Fenistein & van Hecke) 2/3.", "",
                 "| H [mm] | W NGF [mm] | R_c NGF [mm] | W local [mm] | R_c local [mm] | "
                 "R_c 5/2 law [mm] | W Table 7.1 exp. 1 / 2 [mm] |",
                 "| --- | --- | --- | --- | --- | --- | --- |")
        exp = {h: (a, b) for h, a, b in nls.TABLE_7_1}
        local = dict(pick["local"])
        for h, r in pick["ngf"]:
            l = local.get(h)
            e = exp.get(int(h))
            law = R_S * 1e3 * (1 - (h / (R_S * 1e3)) ** 2.5)
            self.out(f"| {h:.0f} | {r['W_surface_mm']:.2f} | {r['R_c_surface_mm']:.2f} | "
                     f"{l['W_surface_mm']:.2f} | {l['R_c_surface_mm']:.2f} | {law:.2f} | "
                     + (f"{e[0]:.2f} / {e[1]:.2f}" if e else "-") + " |")
            if h == 40:
                self.nonlocal_numbers["H40"] = {"ngf": (r["W_surface_mm"], r["R_c_surface_mm"]),
                                                "local": (l["W_surface_mm"], l["R_c_surface_mm"])}
        self.out("")
        self.lines += ["![nonlocal_width_vs_height.png](figures/nonlocal_width_vs_height.png)", "",
                       f"*Made by:* `{cmd}`", ""]

    def numbers(self):
        """The headline numbers, also as numbers.json in the run directory."""
        out = {"dem": self.dem_summaries, "nonlocal": self.nonlocal_numbers,
               "verification_orders": self.verification_orders}
        path = os.path.join(ROOT, self.work, "numbers.json")
        with open(path + ".tmp", "w") as f:
            json.dump(out, f, indent=2, default=str)
        os.replace(path + ".tmp", path)

    def write(self):
        text = ["# Validation", "",
                "Built by `scripts/make_validation_report.py` from the runs it lists; numbers come "
                "from the run outputs (run directories relative to the repository root; `granflow` "
                "is the built binary). The convergence orders are also asserted by the test suite "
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
    parser.add_argument("--dem-fast-wet", help="granflow calibrate output directory of the wet "
                        "fast calibration DEM run (calibrate_fast_wet.prm)")
    parser.add_argument("--dem-fast-wet-run", help="its granflow dem output directory")
    parser.add_argument("--wet-surface-tension", type=float, default=0.2,
                        help="surface tension of the wet DEM run [N/m] (default 0.2)")
    parser.add_argument("--solver-test", default=os.path.join(ROOT, "build", "tests", "solver",
                                                              "solver_test"),
                        help="the solver test binary (records the convergence studies)")
    parser.add_argument("--reuse", action="store_true", help="reuse existing run outputs")
    parser.add_argument("--skip", default="", help="comma-separated sections to skip")
    args = parser.parse_args()
    report = Report(args)
    skip = set(args.skip.split(","))
    for name, section in (("verification", report.verification),
                          ("default", report.default_case), ("refinement", report.refinement),
                          ("filling_height", report.filling_height),
                          ("nonlocal", report.nonlocal_sweep),
                          ("rotation_rate", report.rotation_rate),
                          ("cohesion", report.cohesion)):
        if name not in skip:
            section()
    if args.dem_fast:
        report.dem_fast(args.dem_fast, args.dem_fast_run)
    if args.dem_fast_wet:
        report.dem_fast(args.dem_fast_wet, args.dem_fast_wet_run, wet=True)
    report.dem_dry_vs_wet()
    report.numbers()
    if args.dem_dry:
        report.dem("dry", args.dem_dry, "dry")
    if args.dem_wet:
        report.dem("wet", args.dem_wet, "wet")
    report.write()
    return 0


if __name__ == "__main__":
    sys.exit(main())
