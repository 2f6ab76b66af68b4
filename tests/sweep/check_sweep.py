#!/usr/bin/env python3
"""Checks a granflow sweep.csv: row count, converged flags, and (optionally) that the surface
band centre decreases with the swept value (filling height: the 5/2 law moves the band inward
as H grows)."""
import csv
import os
import sys


def main():
    png = "--png" in sys.argv
    argv = [a for a in sys.argv if a != "--png"]
    path, n_rows, converged = argv[1], int(argv[2]), argv[3]
    monotone = len(argv) > 4 and argv[4] == "R_c_surface_decreasing"
    lines = open(path).read().splitlines()
    assert any(line.startswith("# units: ") for line in lines), "sweep.csv has no units line"
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith("#")))
    assert len(rows) == n_rows, f"{len(rows)} rows, expected {n_rows}"
    flags = "".join(str(int(float(r["converged"]))) for r in rows)
    assert flags == converged, f"converged flags {flags}, expected {converged}"
    for r in rows:
        if r["converged"] == "0":
            assert r["R_c_surface"] == "nan" and int(float(r["exit_code"])) != 0, r
    if monotone:
        rc = [float(r["R_c_surface"]) for r in rows]
        assert all(a > b for a, b in zip(rc, rc[1:])), f"R_c_surface not decreasing: {rc}"
    if png:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            print("no matplotlib: sweep.png not checked")
        else:
            directory = os.path.dirname(path)
            assert os.path.exists(os.path.join(directory, "sweep.png")), "no sweep.png"
    print("sweep.csv ok:", [(r["value"], r["R_c_surface"]) for r in rows])


if __name__ == "__main__":
    main()
