#!/usr/bin/env python3
"""energy.png and torque.png of a granflow DEM run: what a user checks first (did the pour
settle, is the shear steady?).

    python3 scripts/plot_dem.py RUN_DIR [--out-energy PNG] [--out-torque PNG]

energy.png: kinetic, rotational and elastic energy (log scale) and the contact count against
time, the start of shear marked. torque.png: the full-cell torque on the rotating and on the
static wall during shear, with its mean over the second half of the shear (the steady part) as a
dashed line. Reads RUN_DIR/energy.csv and RUN_DIR/torque.csv by column name. Called by
`granflow dem` at the end of a run; written atomically."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402


def shear_start(table):
    """Time at which the shear starts (first row of phase 'shear'), or None."""
    if "phase" not in table:
        return None
    rows = [i for i, p in enumerate(table["phase"]) if str(p) == "shear"]
    return float(table["t"][rows[0]]) if rows else None


def plot_energy(plt, energy, out):
    import numpy as np
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.2))
    t = energy["t"]
    for name in ("kinetic", "rotational", "elastic"):
        if name in energy:
            y = np.where(energy[name] > 0, energy[name], np.nan)
            ax.semilogy(t, y, label=f"{name} [J]")
    bx.plot(t, energy["n_contacts"], label="contacts")
    if "n_bridges" in energy and np.nanmax(energy["n_bridges"]) > 0:
        bx.plot(t, energy["n_bridges"], label="liquid bridges")
    t0 = shear_start(energy)
    for a in (ax, bx):
        if t0 is not None:
            a.axvline(t0, color="k", lw=0.8, ls=":", label="shear starts")
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax.set_ylabel("energy [J]")
    bx.set_ylabel("count [-]")
    fig.suptitle("granflow dem: energies and contacts")
    fig.tight_layout()
    gio.save_figure(fig, out, dpi=110)


def plot_torque(plt, torque, out):
    import numpy as np
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    s = torque["shear_time"]
    shearing = s > 0
    for name, label in (("torque_rotating_full_cell", "rotating wall"),
                        ("torque_static_full_cell", "static wall")):
        if name not in torque or not shearing.any():
            continue
        y = torque[name][shearing]
        line, = ax.plot(s[shearing], y, lw=0.8, label=label)
        steady = s[shearing] >= 0.5 * s[shearing].max()
        if steady.any():
            mean = float(np.mean(y[steady]))
            ax.axhline(mean, color=line.get_color(), ls="--", lw=1,
                       label=f"{label}, mean of 2nd half: {mean:.4g} N m")
    ax.set_xlabel("shear time [s]")
    ax.set_ylabel("torque on the full cell [N m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if not shearing.any():
        ax.set_title("no shear yet (preparation only)")
    fig.suptitle("granflow dem: wall torque")
    fig.tight_layout()
    gio.save_figure(fig, out, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="output directory of granflow dem")
    parser.add_argument("--out-energy", help="PNG to write (default RUN/energy.png)")
    parser.add_argument("--out-torque", help="PNG to write (default RUN/torque.png)")
    args = parser.parse_args()
    plt = gio.require_matplotlib()
    plot_energy(plt, gio.read_csv(os.path.join(args.run, "energy.csv")),
                args.out_energy or os.path.join(args.run, "energy.png"))
    plot_torque(plt, gio.read_csv(os.path.join(args.run, "torque.csv")),
                args.out_torque or os.path.join(args.run, "torque.png"))


if __name__ == "__main__":
    main()
