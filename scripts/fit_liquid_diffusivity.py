#!/usr/bin/python3
"""Fit the liquid diffusivity D_liq of Eq. 6.1 to a DEM run of the planar split-bottom cell
(thesis Sec. 6.3.1): nonlinear least squares of the continuum liquid density Q(x, t) of
`granflow migrate` against the coarse-grained DEM one at the front heights (--fit-to profiles,
the default: Sec. 6.3.1 tunes D_liq "to match the specific liquid volume", Fig. 6.3a), or of the
continuum front x_c(t) against the DEM front (Eq. 6.2; --fit-to fronts), for t >= t_min. The
front trajectories x_c(t) of both are then compared (Fig. 6.3b).

The continuum model uses the DEM-measured band: W(z) = W_top [1 - (1 - z/H)^2]^beta (Eq. 2.34)
fitted to the erf widths of planar_band.csv (written by `granflow cg` with cg_planar.prm), centred
at the split, velocity jump v_y, Q_0 the DEM initial liquid content. D_liq is fitted as log D_liq
(Levenberg-Marquardt, scipy.optimize.least_squares, forward-difference Jacobian); its standard
error is sqrt(s^2 / (J^T J)) with s^2 = SSR / (n - 1), J = d residual / d D_liq.

  /usr/bin/python3 scripts/fit_liquid_diffusivity.py --dem output/cg_planar --granflow build/granflow \
      --migrate parameter_files/migrate_planar.prm --out fit_liquid

Profiles: DEM liquid_profiles.csv (granflow cg: the rows Eq. 6.2 sees, t, z, x, Q) against the
continuum liquid_profiles.csv, interpolated to the DEM x and linearly in time to the window
times, both as Q / Q_0 (the DEM Q_0 of each height); all samples at all heights and windows with
t >= t_min are residuals. The continuum starts, uniform, at the DEM reference window
(t_reference of liquid_front.csv). The DEM noise is correlated in x, so the standard error of a
profile fit is a lower bound.

Writes OUT/d_liq_fit.csv (D_liq, standard error, band, residuals), OUT/front_trajectories.csv
(t, z, DEM and continuum x_c, relative difference), OUT/front_trajectories.png and the best
continuum run in OUT/continuum/. Exit code 2 for bad input, 3 if the fit fails.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import numpy as np
from scipy.optimize import curve_fit, least_squares


def fail(message, code=2):
    print("fit_liquid_diffusivity: error: " + message, file=sys.stderr)
    sys.exit(code)


def read_csv(path):
    if not os.path.isfile(path):
        fail("no file " + path)
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    return {h: np.array([float(r[k]) for r in body]) for k, h in enumerate(header)}


def side_mean(table, side):
    """x_c of one side, or the mean of both where both are defined (the cell is symmetric)."""
    left, right = table["x_c_left"], table["x_c_right"]
    if side == "left":
        return left
    if side == "right":
        return right
    both = np.where(np.isfinite(left) & np.isfinite(right), 0.5 * (left + right), np.nan)
    return np.where(np.isfinite(both), both, np.where(np.isfinite(left), left, right))


def dem_fronts(path, heights, side, t_min, t_max):
    table = read_csv(path)
    fronts = {}
    for z in heights:
        at = np.isclose(table["z"], z, rtol=0, atol=1e-9)
        if not at.any():
            fail("%s has no rows at z = %g m (heights there: %s)"
                 % (path, z, ", ".join("%g" % h for h in sorted(set(table["z"])))))
        t = table["t"][at]
        x = side_mean({k: v[at] for k, v in table.items()}, side)
        keep = (t >= t_min) & (t <= t_max) & np.isfinite(x)
        fronts[z] = (t[keep], x[keep])
        if keep.sum() < 2:
            fail("fewer than 2 DEM front values at z = %g m in [%g, %g] s" % (z, t_min, t_max))
    q0 = float(np.nanmean(table["Q_0"])) if "Q_0" in table else None
    # Q_0 per height (the profiles are compared as Q / Q_0: the DEM Q_0 varies with z)
    q0_at = {z: float(np.nanmean(table["Q_0"][np.isclose(table["z"], z, rtol=0, atol=1e-9)]))
             for z in heights} if "Q_0" in table else {}
    t_ref = float(table["t_reference"][0]) if "t_reference" in table else 0.0
    return fronts, q0, t_ref, q0_at


def band_width_law(band_path, height, z_range):
    """Fit W(z) = W_top [1 - (1 - z/H)^2]^beta (Eq. 2.34) to the DEM erf widths."""
    band = read_csv(band_path)
    z, w = band["z"], band["W"]
    keep = (z >= z_range[0]) & (z <= z_range[1]) & np.isfinite(w) & (w > 0)
    if keep.sum() < 3:
        fail("fewer than 3 band rows in %s with z in [%g, %g] m" % (band_path, *z_range))
    law = lambda zz, w_top, beta: w_top * (1 - (1 - np.minimum(zz / height, 1)) ** 2) ** beta
    (w_top, beta), cov = curve_fit(law, z[keep], w[keep], p0=(w[keep].max(), 0.6))
    centre = float(np.mean(band["R_c"][keep]))
    return float(w_top), float(beta), np.sqrt(np.diag(cov)), centre, z[keep], w[keep]


class Continuum:
    """granflow migrate with the DEM band, evaluated at the DEM times."""

    def __init__(self, args, settings, work):
        self.args, self.settings, self.work, self.runs = args, settings, work, 0
        self.t_ref = 0.0

    def run(self, d_liq, directory):
        command = [self.args.granflow, "migrate", self.args.migrate]
        sets = dict(self.settings)
        sets["Migration/Liquid diffusivity"] = "%.12g" % d_liq
        sets["Output/Directory"] = directory
        for k, v in sets.items():
            command += ["--set", "%s=%s" % (k, v)]
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.runs += 1
        if done.returncode != 0:
            fail("granflow migrate failed (exit %d):\n%s" % (done.returncode, done.stdout[-2000:]),
                 3)
        return read_csv(os.path.join(directory, "liquid_front.csv"))

    def fronts(self, d_liq, directory=None):
        """x_c(t) per height; t on the DEM clock (continuum time + the DEM reference time)."""
        directory = directory or self.work
        table = self.run(d_liq, directory)
        out = {}
        for z in self.args.heights:
            at = np.isclose(table["z"], z, rtol=0, atol=1e-9)
            out[z] = (table["t"][at] + self.t_ref,
                      side_mean({k: v[at] for k, v in table.items()}, "right"))
        self.last_directory = directory
        return out

    def profiles(self):
        """Q(t, x) per height of the last run: (times on the DEM clock, x, Q[time, x])."""
        table = profile_table(os.path.join(self.last_directory, "liquid_profiles.csv"),
                              self.args.heights)
        return {z: (t + self.t_ref, x, q) for z, (t, x, q) in table.items()}


def profile_table(path, heights, t_min=-1e30, t_max=1e30):
    """liquid_profiles.csv (t, z, x, Q) as {z: (t[n_t], x[n_x], Q[n_t, n_x])}."""
    if not os.path.isfile(path):
        fail("no file " + path)
    with open(path) as f:
        for skip, line in enumerate(f, start=1):
            if not line.startswith("#"):
                break
    if line.strip().split(",")[:4] != ["t", "z", "x", "Q"]:
        fail("%s: the columns must be t,z,x,Q" % path)
    data = np.loadtxt(path, delimiter=",", comments="#", skiprows=skip, ndmin=2)
    out = {}
    for z in heights:
        at = np.isclose(data[:, 1], z, rtol=0, atol=1e-9)
        if not at.any():
            fail("%s has no rows at z = %g m" % (path, z))
        t, x, q = data[at, 0], data[at, 2], data[at, 3]
        times = np.unique(t)
        xs = x[t == times[0]]
        grid = q.reshape(times.size, xs.size)
        keep = (times >= t_min) & (times <= t_max)
        out[z] = (times[keep], xs, grid[keep])
    return out


def interpolate_profiles(model, times, xs):
    """Continuum Q (t_model, x_model, Q) at the DEM times and positions (linear in t and x)."""
    tc, xc, qc = model
    in_x = np.array([np.interp(xs, xc, row) for row in qc])
    out = np.empty((times.size, xs.size))
    for j in range(xs.size):
        out[:, j] = np.interp(times, tc, in_x[:, j])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dem", required=True,
                        help="output directory of granflow cg (liquid_front.csv, planar_band.csv)")
    parser.add_argument("--granflow", required=True, help="the granflow executable")
    parser.add_argument("--migrate", default="parameter_files/migrate_planar.prm",
                        help="granflow migrate parameter file of the planar cell")
    parser.add_argument("--out", default="fit_liquid", help="output directory")
    parser.add_argument("--heights", default="0.008,0.012", help="front heights z [m]")
    parser.add_argument("--t-min", type=float, default=2.0,
                        help="fit and compare only for t >= this [s] (initial transient)")
    parser.add_argument("--t-max", type=float, default=1e30, help="... and t <= this [s]")
    parser.add_argument("--side", choices=["mean", "left", "right"], default="mean",
                        help="DEM front side (mean: both sides averaged)")
    parser.add_argument("--initial", type=float, default=2e-5, help="start value of D_liq [m^2]")
    parser.add_argument("--height", type=float, default=0.0176, help="fill height H [m]")
    parser.add_argument("--width", type=float, default=0.066, help="cell width L_x [m]")
    parser.add_argument("--velocity", type=float, default=0.005339663, help="v_y [m/s]")
    parser.add_argument("--band-z", default="0.002,0.015",
                        help="z range [m] of planar_band.csv rows used for W(z)")
    parser.add_argument("--top-width", type=float, default=0.0,
                        help="W_top [m] instead of the fit to planar_band.csv (with --exponent)")
    parser.add_argument("--exponent", type=float, default=0.6, help="beta with --top-width")
    parser.add_argument("--q0", type=float, default=0.0, help="Q_0 (0: the DEM Q_0 column)")
    parser.add_argument("--time-step", type=float, default=0.025, help="continuum dt [s]")
    parser.add_argument("--output-interval", type=float, default=0.25,
                        help="continuum output interval [s]")
    parser.add_argument("--cells", default="132,32", help="continuum cells across, vertical")
    parser.add_argument("--samples", type=int, default=265,
                        help="continuum samples of Q across the cell (Eq. 6.2, profiles)")
    parser.add_argument("--fit-to", choices=["profiles", "fronts"], default="profiles",
                        help="residuals: the liquid density profiles Q(x, t) at the heights "
                        "(Sec. 6.3.1) or the fronts x_c(t)")
    parser.add_argument("--fit-heights", default="",
                        help="heights [m] whose residuals enter the fit (default: --heights); "
                        "the fronts are compared at all --heights")
    parser.add_argument("--compare-from", type=float, default=-1.0,
                        help="compare the fronts for t >= this [s] (end of the initial "
                        "transient; default: --t-min)")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args()
    if args.compare_from < 0:
        args.compare_from = args.t_min
    args.heights = [float(z) for z in args.heights.split(",")]
    if args.fit_heights:
        wanted = [float(z) for z in args.fit_heights.split(",")]
        args.fit_heights = [h for h in args.heights
                            if any(math.isclose(z, h, abs_tol=1e-9) for z in wanted)]
        if len(args.fit_heights) != len(set(wanted)):
            fail("--fit-heights must be a subset of --heights")
    else:
        args.fit_heights = list(args.heights)
    if not (args.initial > 0):
        fail("--initial must be > 0")
    os.makedirs(args.out, exist_ok=True)

    fronts, dem_q0, t_ref, dem_q0_at = dem_fronts(
        os.path.join(args.dem, "liquid_front.csv"), args.heights, args.side,
        min(args.t_min, args.compare_from), args.t_max)
    dem_profiles = None
    if args.fit_to == "profiles":
        dem_profiles = profile_table(os.path.join(args.dem, "liquid_profiles.csv"),
                                     args.heights, args.t_min, args.t_max)
    q0 = args.q0 if args.q0 > 0 else (dem_q0 if dem_q0 and dem_q0 > 0 else 0.01)
    if args.top_width > 0:
        w_top, beta, w_err, centre, band_rows = args.top_width, args.exponent, (0, 0), 0.0, None
    else:
        z_range = [float(v) for v in args.band_z.split(",")]
        w_top, beta, w_err, centre, bz, bw = band_width_law(
            os.path.join(args.dem, "planar_band.csv"), args.height, z_range)
        band_rows = (bz, bw)
    t_end = max(float(t[-1]) for t, _ in fronts.values())
    if dem_profiles is not None:
        t_end = max(t_end, max(float(t[-1]) for t, _, _ in dem_profiles.values()))
    cells = args.cells.split(",")
    settings = {
        "Cell/Geometry": "planar", "Cell/Width": "%.9g" % args.width,
        "Cell/Height": "%.9g" % args.height, "Shear band/Source": "prescribed",
        "Shear band/Velocity jump": "%.9g" % args.velocity,
        "Shear band/Top width": "%.9g" % w_top, "Shear band/Width exponent": "%.9g" % beta,
        "Migration/Equation": "full", "Migration/Reduction": "none",
        "Migration/Initial liquid density": "%.9g" % q0,
        "Time/End time": "%.9g" % (t_end - t_ref), "Time/Time step": "%.9g" % args.time_step,
        "Time/Output interval": "%.9g" % args.output_interval,
        "Mesh/Cells across": cells[0], "Mesh/Cells vertical": cells[1],
        "Output/Front heights": ", ".join("%.9g" % z for z in args.heights),
        "Output/Samples across": "%d" % args.samples,
        "Output/Write fields": "false", "Output/Plot": "false", "Output/Quiet": "true"}
    model = Continuum(args, settings, os.path.join(args.out, "work"))
    model.t_ref = t_ref  # the DEM reference window is the continuum's uniform initial state

    def residuals(log_d):
        c = model.fronts(math.exp(log_d[0]))  # runs granflow migrate; profiles() reads that run
        res = []
        if dem_profiles is not None:
            continuum = model.profiles()
            for z in args.fit_heights:
                t, xs, q = dem_profiles[z]
                res.append((interpolate_profiles(continuum[z], t, xs) / q0
                            - q / dem_q0_at.get(z, q0)).ravel())
            return np.concatenate(res)
        for z in args.fit_heights:
            t, x = fronts[z]
            keep = t >= args.t_min
            tc, xc = c[z]
            ok = np.isfinite(xc)
            res.append(np.interp(t[keep], tc[ok], xc[ok]) - x[keep])
        return np.concatenate(res)

    fit = least_squares(residuals, np.array([math.log(args.initial)]), method="lm",
                        diff_step=1e-3)
    if not fit.success:
        fail("least squares did not converge: " + fit.message, 3)
    d_liq = math.exp(fit.x[0])
    n = fit.fun.size
    ssr = float(np.sum(fit.fun ** 2))
    jac_d = fit.jac[:, 0] / d_liq  # d residual / d D_liq
    sigma2 = ssr / max(n - 1, 1)
    d_err = math.sqrt(sigma2 / float(jac_d @ jac_d))

    best = model.fronts(d_liq, os.path.join(args.out, "continuum"))
    rows, summary = [], []
    for z in args.heights:
        t, x = fronts[z]
        keep = t >= args.compare_from
        t, x = t[keep], x[keep]
        tc, xc = best[z]
        ok = np.isfinite(xc)
        x_model = np.interp(t, tc[ok], xc[ok])
        rel = (x - x_model) / x_model
        rows += [(tt, z, xd, xm, r) for tt, xd, xm, r in zip(t, x, x_model, rel)]
        summary.append((z, float(np.sqrt(np.mean(rel ** 2))), float(np.max(np.abs(rel))),
                        float(np.mean(rel))))

    with open(os.path.join(args.out, "d_liq_fit.csv"), "w") as f:
        f.write("# D_liq of Eq. 6.1 fitted to the DEM %s (Sec. 6.3.1); rms_residual in m "
                "(fronts) or in units of Q_0 (profiles)\n"
                % ("liquid density Q(x, t)" if dem_profiles is not None else "front x_c(t)"))
        f.write("D_liq,D_liq_error,points,rms_residual,fit_to,t_min,t_max,side,W_top,"
                "W_top_error,beta,beta_error,band_centre,Q_0,migrate_runs\n")
        f.write("%.6g,%.3g,%d,%.4g,%s,%g,%g,%s,%.6g,%.3g,%.4g,%.3g,%.4g,%.6g,%d\n"
                % (d_liq, d_err, n, math.sqrt(ssr / n), args.fit_to, args.t_min, t_end,
                   args.side, w_top, w_err[0], beta, w_err[1], centre, q0, model.runs))
        f.write("# per height, t >= %g s: z, rms / max / mean of (x_dem - x_continuum) / "
                "x_continuum\n" % args.compare_from)
        f.write("z,rel_rms,rel_max_abs,rel_mean\n")
        for s in summary:
            f.write("%g,%.4f,%.4f,%.4f\n" % s)
    with open(os.path.join(args.out, "front_trajectories.csv"), "w") as f:
        f.write("# x_c [m] (Eq. 6.2) of the DEM (coarse-grained, %s side) and of the continuum "
                "model with D_liq = %.4g m^2; rel = (dem - continuum) / continuum\n"
                % (args.side, d_liq))
        f.write("t,z,x_c_dem,x_c_continuum,rel\n")
        for r in rows:
            f.write("%.6g,%g,%.6g,%.6g,%.5f\n" % r)
    print("D_liq = %.4g +- %.2g m^2 (fit to %s, %d points, t >= %g s, %d migrate runs)"
          % (d_liq, d_err, args.fit_to, n, args.t_min, model.runs))
    print("band: W_top = %.4g m, beta = %.3g, centre %.3g m" % (w_top, beta, centre))
    for z, rms, mx, mean in summary:
        print("z = %g m, t >= %g s: front relative difference rms %.3f, max %.3f, mean %+.3f"
              % (z, args.compare_from, rms, mx, mean))

    if args.no_plot:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("fit_liquid_diffusivity: no matplotlib, no plot", file=sys.stderr)
        return
    panels = 1 + (band_rows is not None) + (dem_profiles is not None)
    fig, axes = plt.subplots(1, panels, figsize=(5.5 * panels, 4.2))
    axes = list(np.atleast_1d(axes))
    all_dem = dem_fronts(os.path.join(args.dem, "liquid_front.csv"), args.heights, args.side,
                         -1e30, 1e30)[0]
    colours = ["tab:blue", "tab:green", "tab:red", "tab:purple", "tab:orange", "tab:brown",
               "tab:cyan", "tab:olive"]
    for k, z in enumerate(args.heights):
        c = colours[k % len(colours)]
        t, x = all_dem[z]
        axes[0].plot(t, 1e3 * x, "o", ms=3, color=c, alpha=0.6, label="DEM, z = %g mm" % (1e3 * z))
        tc, xc = best[z]
        axes[0].plot(tc, 1e3 * xc, "-", color=c, label="continuum, z = %g mm" % (1e3 * z))
    axes[0].axvline(args.t_min, color="grey", ls=":", lw=1)
    axes[0].set_xlabel("t [s]")
    axes[0].set_ylabel("x_c [mm] (Eq. 6.2)")
    axes[0].set_title("D_liq = %.3g +- %.1g m$^2$" % (d_liq, d_err))
    axes[0].legend(fontsize=8)
    if dem_profiles is not None:
        # Fig. 6.3a: Q(x) of the last windows (mean of the last 4, against noise)
        ax = axes[1]
        continuum = model.profiles()
        for k, z in enumerate(args.heights):
            c = colours[k % len(colours)]
            t, xs, q = dem_profiles[z]
            last = slice(max(0, t.size - 4), t.size)
            model_q = interpolate_profiles(continuum[z], t[last], xs).mean(axis=0)
            ax.plot(1e3 * xs, q[last].mean(axis=0) / dem_q0_at.get(z, q0), ".", ms=3, color=c,
                    label="DEM, z = %g mm" % (1e3 * z))
            ax.plot(1e3 * xs, model_q / q0, "-", color=c, label="continuum")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("Q / Q_0 at t = %.3g s (last 4 windows)" % float(t[-1]))
        ax.legend(fontsize=8)
    if band_rows is not None:
        zz = np.linspace(0, args.height, 100)
        axes[-1].plot(1e3 * band_rows[1], 1e3 * band_rows[0], "o", label="DEM erf fit")
        axes[-1].plot(1e3 * np.maximum(w_top * (1 - (1 - zz / args.height) ** 2) ** beta, 0),
                     1e3 * zz, "-", label="Eq. 2.34: W_top %.2f mm, beta %.2f" % (1e3 * w_top, beta))
        axes[-1].set_xlabel("W [mm]")
        axes[-1].set_ylabel("z [mm]")
        axes[-1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "front_trajectories.png"), dpi=120)


if __name__ == "__main__":
    main()
