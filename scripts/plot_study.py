#!/usr/bin/env python3
"""study.png of a granflow study: for every held-out run the band centre R_c(z) and width W(z)
of each predicted continuum model against the DEM band (the compared heights; the shaded
height range 0.1 H .. 0.9 H is where the targets are evaluated), and a last panel with the
coefficient spread: each fitted coefficient relative to its value, with its fit error and, when
calibrate reports an ensemble, the per-replica values.

    python3 scripts/plot_study.py STUDY_DIR [--out STUDY_DIR/study.png]

Reads STUDY_DIR/study.json and STUDY_DIR/compare/<run>/<model>/comparison.csv (columns by name).
Called by `granflow study`; written atomically."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402


def number(x):
    return float(x) if isinstance(x, (int, float)) and math.isfinite(float(x)) else float("nan")


def coefficient_panel(ax, calibration):
    coefficients = calibration.get("coefficients") or {}
    ensemble = calibration.get("ensemble") or {}
    names = [n for n, c in coefficients.items() if c.get("determined")]
    for k, name in enumerate(names):
        c = coefficients[name]
        value = number(c.get("value"))
        if not value:
            continue
        error = number(c.get("standard_error"))
        ax.errorbar([k], [1.0], yerr=[[error / abs(value)] if math.isfinite(error) else [0.0]],
                    fmt="ks", capsize=4, label="fit error" if k == 0 else None)
        e = ensemble.get(name) if isinstance(ensemble, dict) else None
        if isinstance(e, dict) and e.get("replica_values"):
            replicas = [number(v) / value for v in e["replica_values"]]
            ax.plot([k] * len(replicas), replicas, "o", color="tab:orange", alpha=0.7,
                    label="replicas" if k == 0 else None)
            if e.get("spread_exceeds_3_fit_errors"):
                ax.annotate("spread > 3 fit errors", (k, 1.0), textcoords="offset points",
                            xytext=(4, 8), fontsize=7, color="tab:red")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=30, fontsize=8)
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_ylabel("coefficient / calibrated value")
    ax.set_title("coefficients (fit runs)")
    ax.grid(alpha=0.3)
    if names:
        ax.legend(fontsize=8)


def main():
    args, plt = gio.plot_command(__doc__, "study", "output directory of granflow study",
                                 "study.png")

    with open(os.path.join(args.study, "study.json")) as f:
        study = json.load(f)
    heldout = study.get("heldout") or {}
    runs = sorted(heldout)
    n_rows = max(1, len(runs))
    fig, axes = plt.subplots(n_rows + 1, 2, figsize=(11, 3.6 * (n_rows + 1)), squeeze=False)
    mm = 1e3
    colours = {"local": "tab:blue", "nonlocal": "tab:green"}
    for i, run in enumerate(runs):
        ax_r, ax_w = axes[i]
        dem_drawn = False
        for model, result in sorted(heldout[run].items()):
            if not isinstance(result, dict):
                continue
            path = os.path.join(args.study, "compare", run, model, "comparison.csv")
            if not os.path.exists(path):
                continue
            t = gio.read_csv(path)
            z = t["z"] * mm
            label = (f"{model}: max |dR_c| {number(result.get('max_abs_dR_c_mm')):.2f} mm, "
                     f"W err {number(result.get('mean_relative_width_error')):.2f}, "
                     f"torque x{number(result.get('torque_ratio')):.2f}")
            ax_r.plot(t["R_c_continuum"] * mm, z, "-", color=colours.get(model), label=label)
            ax_w.plot(t["W_continuum"] * mm, z, "-", color=colours.get(model), label=model)
            if not dem_drawn:
                ax_r.errorbar(t["R_c_dem"] * mm, z, xerr=t["R_c_error_dem"] * mm, fmt="k.",
                              ms=4, label="DEM")
                ax_w.errorbar(t["W_dem"] * mm, z, xerr=t["W_error_dem"] * mm, fmt="k.", ms=4,
                              label="DEM")
                dem_drawn = True
            window = result.get("window_m")
            if window:
                for ax in (ax_r, ax_w):
                    ax.axhspan(window[0] * mm, window[1] * mm, color="0.92", zorder=0)
        ax_r.set_title(f"{run}: band centre")
        ax_w.set_title(f"{run}: band width")
        ax_r.set_xlabel("R_c [mm]")
        ax_w.set_xlabel("W [mm]")
        for ax in (ax_r, ax_w):
            ax.set_ylabel("z [mm]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    if not runs:
        axes[0][0].text(0.5, 0.5, "no held-out comparison yet", ha="center", transform=axes[0][0].transAxes)
    coefficient_panel(axes[n_rows][0], study.get("calibration") or {})
    # timings of the steps
    ax_t = axes[n_rows][1]
    timings = {k: v for k, v in (study.get("timings_s") or {}).items() if k != "total"}
    ax_t.barh(list(timings), [v / 60.0 for v in timings.values()], color="0.5")
    ax_t.set_xlabel("wall time of the steps [min] (reused: when they ran)")
    ax_t.set_title(f"study: {study.get('status')}, {study.get('failed_steps', 0)} failed step(s), "
                   f"DEM {number(study.get('dem_core_hours')):.2f} core-hours")
    ax_t.grid(alpha=0.3)
    fig.tight_layout()
    gio.save_figure(fig, args.out or os.path.join(args.study, "study.png"), dpi=100)


if __name__ == "__main__":
    main()
