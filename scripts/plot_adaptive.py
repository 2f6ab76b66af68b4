#!/usr/bin/env python3
"""The adapted mesh over the shear band, and the band's convergence against graded-global
refinement (docs/solver.md, "Adaptive refinement").

    python3 scripts/plot_adaptive.py ADAPTIVE_RUN --graded REFINE_RUN [--also DIR:LABEL] [--out PNG]

ADAPTIVE_RUN is the output directory of `granflow solve` with Mesh/Adaptive refinement/Cycles
> 0 (refinement.csv, shear_band.csv, the last solution_cycle_K.*.vtu); REFINE_RUN that of
`granflow refine ... --levels 4` (refinement.csv, whose last level is the reference). Left: the
cells of the last cycle (read from its VTU pieces) over omega / (2 pi f) (omega_field.csv) with
the fitted band centre R_c(z) and R_c +- W (and a zoom at the split); right: |R_c - R_c,ref| and |W - W_ref|, the largest
over H/4, H/2, 3H/4 and H, against the DoFs of each cycle and of each graded level."""
import argparse
import base64
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granflow_io as gio  # noqa: E402

HEIGHTS = ["quarter", "half", "three_quarter", "surface"]


def vtu_array(element, header_type, compressed):
    """The values of one binary DataArray of a VTU file (deal.II: base64, zlib-compressed
    blocks with a separately encoded header, or uncompressed with a size prefix)."""
    import numpy as np
    types = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
             "UInt8": np.uint8, "Int64": np.int64, "UInt32": np.uint32, "UInt64": np.uint64}
    dtype = types[element.get("type")]
    htype = np.uint64 if header_type == "UInt64" else np.uint32
    hsize = np.dtype(htype).itemsize
    text = "".join(element.text.split())
    if not compressed:
        raw = base64.b64decode(text)
        return np.frombuffer(raw[hsize:], dtype=dtype)
    # Header: n_blocks, block size, last block size, compressed sizes (base64 on its own).
    first = base64.b64decode(text[:((3 * hsize + 2) // 3) * 4])
    n_blocks = int(np.frombuffer(first[:hsize], dtype=htype)[0])
    header_chars = (((3 + n_blocks) * hsize + 2) // 3) * 4
    header = np.frombuffer(base64.b64decode(text[:header_chars]), dtype=htype)
    sizes = header[3:3 + n_blocks]
    data = base64.b64decode(text[header_chars:])
    out, offset = [], 0
    for s in sizes:
        out.append(zlib.decompress(data[offset:offset + int(s)]))
        offset += int(s)
    return np.frombuffer(b"".join(out), dtype=dtype)


def read_cells(pieces):
    """Corner coordinates (n, 4, 2) of the mesh cells in the VTU pieces of one cycle. deal.II
    writes one patch per cell with (k+1)^2 points in lexicographic order (k subdivisions)."""
    import numpy as np
    cells = []
    for path in pieces:
        root = ET.parse(path).getroot()
        header_type = root.get("header_type", "UInt32")
        compressed = root.get("compressor") is not None
        piece = root.find(".//Piece")
        n_points = int(piece.get("NumberOfPoints"))
        n_sub = int(piece.get("NumberOfCells"))
        if n_points == 0:
            continue
        points = vtu_array(piece.find("Points/DataArray"), header_type, compressed)
        points = points.reshape(n_points, 3)[:, :2].astype(float)
        # (k+1)^2 / k^2 = n_points / n_sub fixes k
        ratio = n_points / n_sub
        k = next(k for k in range(1, 9) if abs((k + 1) ** 2 / k ** 2 - ratio) < 1e-9)
        per = (k + 1) ** 2
        patches = points.reshape(-1, per, 2)
        corners = patches[:, [0, k, per - 1, per - 1 - k], :]
        cells.append(corners)
    return np.concatenate(cells)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="output directory of the adaptive granflow solve")
    parser.add_argument("--graded", required=True,
                        help="output directory of granflow refine (its last level is the reference)")
    parser.add_argument("--also", action="append", default=[], metavar="DIR:LABEL",
                        help="add the errors of another adaptive run (e.g. another indicator)")
    parser.add_argument("--out", default="docs/figures/adaptive_refinement.png")
    args = parser.parse_args()
    plt = gio.require_matplotlib()
    import numpy as np
    from matplotlib.collections import PolyCollection

    mm = 1e3
    adaptive = gio.read_csv(os.path.join(args.run, "refinement.csv"))
    graded = gio.read_csv(os.path.join(args.graded, "refinement.csv"))
    band = gio.read_csv(os.path.join(args.run, "shear_band.csv"))
    summary = gio.read_summary(args.run)
    last = int(adaptive["cycle"][-1])
    pieces = sorted(glob.glob(os.path.join(args.run, f"solution_cycle_{last}.*.vtu")),
                    key=lambda p: int(re.findall(r"\.(\d+)\.vtu$", p)[0]))
    if not pieces:
        sys.exit(f"plot_adaptive.py: no solution_cycle_{last}.*.vtu in {args.run} "
                 "(Output/Write fields = false?)")
    cells = read_cells(pieces)

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [2.2, 1, 1.3]})
    field_path = os.path.join(args.run, "omega_field.csv")
    for k, ax in enumerate(axes[:2]):
        if os.path.exists(field_path):
            field = gio.read_csv(field_path)
            zs, rs = np.unique(field["z"]), np.unique(field["r"])
            f = summary.get("rotation_frequency_rps", float("nan"))
            omega = field["omega"].reshape(len(zs), len(rs)) / (2 * np.pi * f)
            ax.pcolormesh(rs * mm, zs * mm, omega, shading="gouraud", cmap="viridis",
                          vmin=0.0, vmax=1.0, alpha=0.55)
        ax.add_collection(PolyCollection(cells * mm, facecolors="none", edgecolors="k",
                                         linewidths=0.15 if k == 0 else 0.3))
        z, R_c, W = band["z"] * mm, band["R_c"] * mm, band["W"] * mm
        ax.plot(R_c, z, "r-", lw=1.2, label="$R_c(z)$")
        ax.plot(R_c - W, z, "r--", lw=0.9, label="$R_c \\pm W$")
        ax.plot(R_c + W, z, "r--", lw=0.9)
        ax.set_xlabel("r [mm]")
        ax.set_ylabel("z [mm]")
    H = summary["filling_height_m"] * mm
    axes[0].set_xlim(summary["inner_radius_m"] * mm, summary["outer_radius_m"] * mm)
    axes[0].set_ylim(0, H)
    axes[0].set_title(f"cycle {last}: {int(adaptive['n_cells'][-1])} cells, "
                      f"{int(adaptive['n_dofs'][-1])} DoFs")
    axes[0].legend(loc="upper left", fontsize=8)
    R_s = summary["split_radius_m"] * mm
    axes[1].set_xlim(R_s - 8, R_s + 4)
    axes[1].set_ylim(0, 8)
    axes[1].set_title("at the split")

    ax = axes[2]
    ref = {h: (graded[f"R_c_{h}"][-1], graded[f"W_{h}"][-1]) for h in HEIGHTS}

    def errors(table, n):
        e_R = np.max([np.abs(table[f"R_c_{h}"][:n] - ref[h][0]) for h in HEIGHTS], axis=0)
        e_W = np.max([np.abs(table[f"W_{h}"][:n] - ref[h][1]) for h in HEIGHTS], axis=0)
        return e_R * mm, e_W * mm

    n_graded = len(graded) - 1
    gR, gW = errors(graded, n_graded)
    aR, aW = errors(adaptive, len(adaptive))
    ax.loglog(graded["n_dofs"][:n_graded], gR, "s-", color="C0", label="graded global: $R_c$")
    ax.loglog(graded["n_dofs"][:n_graded], gW, "s--", color="C0", mfc="none", label="graded: $W$")
    name = summary.get("adaptive_refinement", {}).get("indicator", "adaptive")
    ax.loglog(adaptive["n_dofs"], aR, "o-", color="C3", label=f"adaptive, {name}: $R_c$")
    ax.loglog(adaptive["n_dofs"], aW, "o--", color="C3", mfc="none", label=f"adaptive, {name}: $W$")
    for k, spec in enumerate(args.also):
        directory, _, label = spec.partition(":")
        other = gio.read_csv(os.path.join(directory, "refinement.csv"))
        oR, oW = errors(other, len(other))
        ax.loglog(other["n_dofs"], oR, "^-", color=f"C{k + 4}", label=f"{label}: $R_c$")
        ax.loglog(other["n_dofs"], oW, "^--", color=f"C{k + 4}", mfc="none", label=f"{label}: $W$")
    ax.axhline(0.05, color="gray", lw=0.8, ls=":")
    ax.axvline(graded["n_dofs"][-1] / 3, color="gray", lw=0.8, ls=":")
    ax.set_xlabel("DoFs")
    ax.set_ylabel("max over H/4, H/2, 3H/4, H of |x - x_ref| [mm]")
    ax.set_title(f"vs graded level {n_graded} ({int(graded['n_dofs'][-1])} DoFs)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    gio.save_figure(fig, args.out, dpi=150)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
