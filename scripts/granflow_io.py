#!/usr/bin/env python3
"""Read granflow's result files into numpy arrays (numpy; h5py for DEM snapshots).

    import granflow_io as gio
    summary = gio.read_summary("output/split_bottom_dry")         # summary.json -> dict
    band = gio.read_csv("output/split_bottom_dry/shear_band.csv")  # columns by name
    band["z"], band["R_c"], band.units["R_c"]                      # arrays, "m"
    snap = gio.read_snapshot("RUN/snapshots/snapshot_000010.h5")   # DEM particles + contacts
    snap["particles/position"], snap.attrs["time"]

CSV files: `#` lines are comments (a `# units: name [unit]; ...` line gives the units), then one
header line of column names, then rows. Numeric columns become float arrays (`nan` and empty
fields are NaN); other columns (e.g. `reason`, empty where there is a band) stay arrays of str. The plotting scripts of
granflow use this module; docs/outputs.md lists every file and column.

A plotting script calls require_matplotlib() first: without matplotlib it exits with code 75,
which granflow reports as a notice (the plot is skipped, the run is not failed).
"""
import argparse
import json
import os
import re
import sys

import numpy as np

EXIT_NO_MATPLOTLIB = 75


class Table:
    """A CSV table: t[name] -> numpy array, t.columns (file order), t.units, t.comments."""

    def __init__(self, columns, data, units, comments, path):
        self.columns = columns
        self.data = data
        self.units = units
        self.comments = comments
        self.path = path

    def __getitem__(self, name):
        try:
            return self.data[name]
        except KeyError:
            raise KeyError(f"{self.path}: no column '{name}' (columns: {', '.join(self.columns)})")

    def __contains__(self, name):
        return name in self.data

    def __len__(self):
        return len(next(iter(self.data.values()))) if self.data else 0

    def get(self, name, default=None):
        return self.data.get(name, default)


_UNIT = re.compile(r"^\s*([^\[\];]+?)\s*\[([^\]]*)\]")


def parse_units(line):
    """`units: z [m]; R_c, W [m]; reason [-]` -> {"z": "m", "R_c": "m", "W": "m", ...}.
    Text after the brackets and `name = definition` forms are allowed; names with `*` are
    patterns (`u_*`) and kept as written."""
    units = {}
    body = line.split(":", 1)[1] if line.lstrip().startswith("units:") else line
    for part in body.split(";"):
        m = _UNIT.match(part)
        if not m:
            continue
        for name in m.group(1).split(","):
            name = re.sub(r"\(.*?\)", "", name).split("=")[0].strip()
            if name:
                units[name] = m.group(2).strip()
    return units


def _number(field):
    field = field.strip()
    if field == "":
        return float("nan")
    return float(field)


def read_csv(path):
    """Read a granflow CSV file (skipping `#` lines) into a Table of numpy arrays."""
    comments, units, header, rows = [], {}, None, []
    in_units = False
    with open(path) as f:
        for line in f:
            stripped = line.strip()
            if not stripped:
                continue
            if stripped.startswith("#"):
                text = stripped[1:].strip()
                comments.append(text)
                # a units line, and its continuation lines (`#   ...`) if it ends with `;`
                continuation = in_units and stripped[1:2].isspace() and stripped[1:].startswith("  ")
                if text.startswith("units:") or continuation:
                    units.update(parse_units(text))
                    in_units = True
                else:
                    in_units = False
                continue
            fields = [x.strip() for x in line.rstrip("\r\n").split(",")]
            if header is None:
                header = fields
            else:
                if len(fields) != len(header):
                    raise ValueError(f"{path}: a row has {len(fields)} fields, the header "
                                     f"{len(header)}")
                rows.append(fields)
    if header is None:
        raise ValueError(f"{path}: no header line")
    data = {}
    for i, name in enumerate(header):
        column = [r[i] for r in rows]
        try:
            # a column of empty fields only (e.g. `reason` where every height has a band) is text
            if column and not any(x for x in column):
                raise ValueError
            data[name] = np.array([_number(x) for x in column], dtype=float)
        except ValueError:
            data[name] = np.array(column, dtype=str)
    return Table(header, data, units, comments, path)


def read_summary(path):
    """summary.json (or any granflow JSON) as a dict; a directory means its summary.json.
    JSON null (a value granflow could not determine) becomes NaN for convenience."""
    if os.path.isdir(path):
        path = os.path.join(path, "summary.json")
    with open(path) as f:
        summary = json.load(f)
    return {k: (float("nan") if v is None else v) for k, v in summary.items()}


class Snapshot:
    """A DEM snapshot: s["particles/position"] (n x 3), s["contacts/force"], ...; s.attrs has
    time, shear_time, step and the cell geometry (R_i, R_s, R_o, H, ...)."""

    def __init__(self, data, attrs, path):
        self.data = data
        self.attrs = attrs
        self.path = path

    def __getitem__(self, name):
        return self.data[name]

    def __contains__(self, name):
        return name in self.data

    def keys(self):
        return self.data.keys()


def read_snapshot(path):
    """Read every dataset and file attribute of a granflow DEM snapshot (HDF5)."""
    try:
        import h5py
    except ImportError:
        raise ImportError("reading DEM snapshots needs h5py (Debian: python3-h5py)")
    data, attrs = {}, {}
    with h5py.File(path, "r") as f:
        for key, value in f.attrs.items():
            attrs[key] = value.decode() if isinstance(value, bytes) else value
            if isinstance(attrs[key], np.ndarray) and attrs[key].size == 1:
                attrs[key] = attrs[key].item()

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data[name] = obj[()]

        f.visititems(visit)
    return Snapshot(data, attrs, path)


def require_matplotlib():
    """Import matplotlib with the file-only Agg backend and return pyplot; without matplotlib,
    say so and exit with EXIT_NO_MATPLOTLIB (granflow then skips the plot with a notice)."""
    try:
        import matplotlib
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib); no plot",
              file=sys.stderr)
        sys.exit(EXIT_NO_MATPLOTLIB)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_command(doc, directory, directory_help, png, add_arguments=None):
    """The command line of a plot script over one output directory: the directory (argument
    `directory`), --out PNG (default DIRECTORY/png) and what add_arguments(parser) adds.
    Returns the parsed arguments and pyplot (require_matplotlib)."""
    parser = argparse.ArgumentParser(description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument(directory, help=directory_help)
    parser.add_argument("--out", help="PNG to write (default %s/%s)" % (directory.upper(), png))
    if add_arguments:
        add_arguments(parser)
    return parser.parse_args(), require_matplotlib()


def save_figure(fig, path, **kwargs):
    """Write the figure atomically (temporary file + rename), so a reader never sees half a PNG."""
    directory, name = os.path.split(os.path.abspath(path))
    temporary = os.path.join(directory, f".{name}.tmp{os.getpid()}.png")
    try:
        fig.savefig(temporary, **kwargs)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
