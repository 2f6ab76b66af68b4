#!/usr/bin/env python3
"""Checks a granflow sweep.csv: row count, converged flags, and (optionally) that the surface
band centre decreases with the swept value (filling height: the 5/2 law moves the band inward
as H grows)."""
import csv
import sys


def main():
    path, n_rows, converged = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    monotone = len(sys.argv) > 4 and sys.argv[4] == "R_c_surface_decreasing"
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
    print("sweep.csv ok:", [(r["value"], r["R_c_surface"]) for r in rows])


if __name__ == "__main__":
    main()
