#!/usr/bin/env python3
"""band.png of a granflow solve: the normalized angular velocity omega / (2 pi f) in the r-z
plane with the fitted band centre R_c(z) and R_c +- W/2 over it, and R_c(z), W(z) panels.

    python3 scripts/plot_band.py RUN_DIR [--out RUN_DIR/band.png]

Reads RUN_DIR/shear_band.csv, summary.json and, when present, omega_field.csv (z,r,omega on a
regular grid; the planar cell has none, its plot has the two band panels only). Heights
without a band (the `reason` column of shear_band.csv) are gaps in the curves. Called by
`granflow solve` and `granflow refine`; the PNG is written atomically."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402


def main():
    args, plt = gio.plot_command(
        __doc__, "run", "output directory of granflow solve", "band.png",
        lambda parser: parser.add_argument(
            "--compare", action="append", default=[], metavar="DIR",
            help="overlay R_c(z), W(z) of another run (e.g. coarser levels)"))
    import numpy as np

    band = gio.read_csv(os.path.join(args.run, "shear_band.csv"))
    summary = gio.read_summary(args.run)
    planar = "x_c_mid_height_m" in summary or summary.get("cell") == "planar"
    centre = "x_c" if planar else "R_c"
    mm = 1e3
    z = band["z"] * mm
    R_c = band["R_c"] * mm
    W = band["W"] * mm
    # heights without a band: a reason given (or, in older files, no finite R_c)
    reasons = band["reason"] if "reason" in band else np.array([""] * len(band))
    missing = np.array([str(r) not in ("", "nan") for r in reasons]) | ~np.isfinite(R_c)
    n_missing = int(missing.sum())

    field_path = os.path.join(args.run, "omega_field.csv")
    has_field = os.path.exists(field_path)
    n_panels = 3 if has_field else 2
    widths = [2.2, 1, 1] if has_field else [1, 1]
    fig, axes = plt.subplots(1, n_panels, figsize=(4.2 * n_panels + 2, 4.6),
                             gridspec_kw={"width_ratios": widths})
    k = 0
    if has_field:
        ax = axes[0]
        field = gio.read_csv(field_path)
        zs = np.unique(field["z"])
        rs = np.unique(field["r"])
        if len(zs) * len(rs) == len(field):
            f = summary.get("rotation_frequency_rps", float("nan"))
            omega = field["omega"].reshape(len(zs), len(rs)) / (2 * np.pi * f)
            mesh = ax.pcolormesh(rs * mm, zs * mm, omega, shading="gouraud", cmap="viridis",
                                 vmin=0.0, vmax=1.0)
            fig.colorbar(mesh, ax=ax, label=r"$\omega / (2\pi f)$ [-]")
        ax.plot(R_c, z, "w-", lw=2, label=r"$R_c(z)$")
        ax.plot(R_c - 0.5 * W, z, "w--", lw=1, label=r"$R_c \pm W/2$")
        ax.plot(R_c + 0.5 * W, z, "w--", lw=1)
        if "split_radius_m" in summary:
            ax.axvline(summary["split_radius_m"] * mm, color="r", lw=0.8, ls=":", label="split $R_s$")
        ax.set_xlabel("r [mm]")
        ax.set_ylabel("z [mm]")
        ax.set_title("angular velocity and shear band")
        ax.legend(loc="upper left", fontsize=8, framealpha=0.6)
        k = 1
    others = []
    for other in args.compare:
        b = gio.read_csv(os.path.join(other, "shear_band.csv"))
        others.append((os.path.basename(os.path.normpath(other)), b["z"] * mm, b["R_c"] * mm,
                       b["W"] * mm))
    label = os.path.basename(os.path.normpath(os.path.abspath(args.run)))
    ax = axes[k]
    for name, zo, Ro, _ in others:
        ax.plot(Ro, zo, "-", lw=1, alpha=0.7, label=name)
    ax.plot(R_c, z, "o-", ms=3, color="k" if others else "C0", label=label)
    if missing.any():
        # heights without a band: red marks at the left edge of the R_c panel
        ax.plot(np.zeros(missing.sum()), z[missing], "rx", ms=5, clip_on=False,
                transform=ax.get_yaxis_transform(), label="no band")
    if others or missing.any():
        ax.legend(fontsize=8)
    ax.set_xlabel(f"{centre} [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"band centre {centre}(z)")
    ax.grid(alpha=0.3)
    ax = axes[k + 1]
    for name, zo, _, Wo in others:
        ax.plot(Wo, zo, "-", lw=1, alpha=0.7, label=name)
    ax.plot(W, z, "o-", ms=3, color="k" if others else "C1", label=label)
    ax.set_xlabel("W [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title("band width W(z)")
    ax.grid(alpha=0.3)
    title = label
    if n_missing:
        title += f": {n_missing} of {len(z)} heights without a band (see shear_band.csv reason)"
    fig.suptitle(title)
    fig.tight_layout()
    gio.save_figure(fig, args.out or os.path.join(args.run, "band.png"), dpi=110)


if __name__ == "__main__":
    main()
