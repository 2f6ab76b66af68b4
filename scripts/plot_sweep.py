#!/usr/bin/env python3
"""sweep.png of a granflow sweep: band centre and width (surface and mid-height) and torque
against the swept value; points that failed (converged = 0) are marked on the axis.

    python3 scripts/plot_sweep.py SWEEP_DIR [--out SWEEP_DIR/sweep.png]

Reads SWEEP_DIR/sweep.csv (columns by name). Called by `granflow sweep`; written atomically."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402


def main():
    args, plt = gio.plot_command(__doc__, "sweep", "output directory of granflow sweep",
                                 "sweep.png")
    import numpy as np

    table = gio.read_csv(os.path.join(args.sweep, "sweep.csv"))
    parameter = "value"
    for c in table.comments:
        m = re.search(r"sweep over '([^']+)'", c)
        if m:
            parameter = m.group(1)
    x = table["value"]
    ok = table["converged"] == 1
    mm = 1e3
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3))
    panels = [
        (axes[0], [("R_c_surface", "surface"), ("R_c_half", "H/2")], mm, "band centre R_c [mm]"),
        (axes[1], [("W_surface", "surface"), ("W_half", "H/2")], mm, "band width W [mm]"),
        (axes[2], [("torque_rotating_Nm", "rotating boundary")], 1.0, "torque [N m]"),
    ]
    for ax, columns, scale, label in panels:
        for name, legend in columns:
            if name in table:
                ax.plot(x[ok], table[name][ok] * scale, "o-", label=legend)
        if (~ok).any():
            # at the bottom edge, not at a made-up value
            ax.plot(x[~ok], np.zeros((~ok).sum()), "rx", ms=9, clip_on=False,
                    transform=ax.get_xaxis_transform(), label="failed (see solve.log)")
        ax.set_xlabel(parameter)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"granflow sweep over {parameter}: {int(ok.sum())} of {len(x)} points converged")
    fig.tight_layout()
    gio.save_figure(fig, args.out or os.path.join(args.sweep, "sweep.png"), dpi=110)


if __name__ == "__main__":
    main()
