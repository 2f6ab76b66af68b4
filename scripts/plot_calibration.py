#!/usr/bin/env python3
"""Plot each fit of `granflow calibrate` with its data.

Usage: plot_calibration.py OUTPUT_DIRECTORY

Reads calibration.json, calibration_data.csv and dem_shear_band.csv (columns by name) from the
output directory of `granflow calibrate` and writes one PNG per fit: fit_softness.png,
fit_mu_I.png, fit_surface.png, fit_creep.png, fit_cohesion.png, fit_mohr_coulomb.png,
fit_band_width.png.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402

plt = gio.require_matplotlib()


def read_csv(path, finite=None):
    """Numeric columns as lists; with `finite`, only the rows where that column is finite
    (dem_shear_band.csv: heights without a band have nan and a reason)."""
    table = gio.read_csv(path)
    keep = [i for i in range(len(table))
            if finite is None or math.isfinite(table[finite][i])]
    return {k: [float(table[k][i]) for i in keep] for k in table.columns
            if table[k].dtype.kind == "f"}


def coefficient(cal, name):
    return cal["coefficients"][name]["value"]


def main(directory):
    cal = json.load(open(os.path.join(directory, "calibration.json")))
    data = read_csv(os.path.join(directory, "calibration_data.csv"))
    c = {k: v["value"] for k, v in cal["coefficients"].items()}

    def mu_I(I):
        return c["mu_o"] + (c["mu_inf"] - c["mu_o"]) / (1 + c["I_o"] / I)

    def f_p(ps):
        return 1 - (ps / c["p_o_star"]) ** c["beta"]

    def f_g(pg):
        return 1 - c["a_prime"] * math.exp(-pg / c["p_go_star"])

    n = len(data.get("mu", []))
    dry_centre = [i for i in range(n) if data["wet"][i] == 0 and data["centre"][i] == 1]
    dry_all = [i for i in range(n) if data["wet"][i] == 0]
    wet_centre = [i for i in range(n) if data["wet"][i] == 1 and data["centre"][i] == 1]

    def figure(name, xlabel, ylabel, points, curve, logx=False):
        fig, ax = plt.subplots(figsize=(5, 3.6))
        if points[0]:
            ax.plot(points[0], points[1], "o", ms=3, alpha=0.6, label="DEM (coarse-grained)")
        if curve and curve[0]:
            ax.plot(curve[0], curve[1], "k-", label="fit")
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(directory, name), dpi=120)
        plt.close(fig)

    def span(values, log=False, m=100):
        v = [x for x in values if x > 0 or not log]
        if not v:
            return []
        lo, hi = min(v), max(v)
        if log:
            return [lo * (hi / lo) ** (k / (m - 1)) for k in range(m)]
        return [lo + (hi - lo) * k / (m - 1) for k in range(m)]

    ps = [data["p_star"][i] for i in dry_centre]
    xs = span(ps)
    figure("fit_softness.png", "p*", "mu", (ps, [data["mu"][i] for i in dry_centre]),
           (xs, [c["mu_o"] * f_p(x) for x in xs]))
    I = [data["I"][i] for i in dry_centre]
    xs = span(I, True)
    figure("fit_mu_I.png", "I", "mu / f_p", (I, [data["mu"][i] / f_p(data["p_star"][i]) for i in dry_centre]),
           (xs, [mu_I(x) for x in xs]), logx=True)
    pg = [data["pg_star"][i] for i in dry_centre]
    xs = span(pg)
    figure("fit_surface.png", "p_g*", "mu / (mu_I f_p)",
           (pg, [data["mu"][i] / (mu_I(data["I"][i]) * f_p(data["p_star"][i])) for i in dry_centre]),
           (xs, [f_g(x) for x in xs]))
    I = [data["I"][i] for i in dry_all]
    xs = span(I, True)
    figure("fit_creep.png", "I", "mu / (mu_I f_p f_g)",
           (I, [data["mu"][i] / (mu_I(data["I"][i]) * f_p(data["p_star"][i]) * f_g(data["pg_star"][i]))
                for i in dry_all]),
           (xs, [1 - math.exp(-((x / c["I_star"]) ** c["alpha1"])) for x in xs]), logx=True)
    if wet_centre:
        Bo = [data["Bo"][i] for i in wet_centre]
        xs = span(Bo)
        mw = cal["mu_o_wet"]["value"]
        figure("fit_cohesion.png", "Bo", "mu / ((mu_I/mu_o) f_p f_g)",
               (Bo, [data["mu"][i] * c["mu_o"] / (mu_I(data["I"][i]) * f_p(data["p_star"][i])
                                                  * f_g(data["pg_star"][i])) for i in wet_centre]),
               (xs, [mw * (1 + c["a"] * x) for x in xs]))
    mc = cal["mohr_coulomb"]["coefficients"]
    src = wet_centre if wet_centre else dry_centre
    p = [data["p"][i] for i in src]
    xs = span(p)
    figure("fit_mohr_coulomb.png", "p [Pa]", "tau [Pa]", (p, [data["tau"][i] for i in src]),
           (xs, [mc["mu"]["value"] * x + mc["c"]["value"] for x in xs]))

    band_file = os.path.join(directory, "dem_shear_band.csv")
    bands = read_csv(band_file, finite="W") if os.path.exists(band_file) else {}
    if bands.get("z"):
        wf = cal["shear_band"]["width_fit"]["coefficients"]
        H = cal["shear_band"]["H"]
        zs = span(bands["z"])
        figure("fit_band_width.png", "z [m]", "W [m]", (bands["z"], bands["W"]),
               (zs, [wf["W_top"]["value"] * max(1 - (1 - z / H) ** 2, 0) ** wf["beta"]["value"]
                     for z in zs]))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
