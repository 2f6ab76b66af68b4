#!/usr/bin/python3
"""The XDMF sidecars of DEM snapshots describe their HDF5 files correctly: every DataItem names
a dataset that exists with the stated dimensions and number type, the Polyvertex topology has one
element per particle, and snapshots.xmf holds one grid per snapshot in increasing time. This is
what ParaView's Xdmf reader needs to open the particles. Text dumps, where written, hold the
same particles as their snapshots.
  xdmf_check.py SNAPSHOT_DIRECTORY"""
import glob
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

directory = sys.argv[1]
types = {("Float", "8"): np.float64, ("Int", "8"): np.int64, ("UChar", "1"): np.uint8}
failures = []


def check_grid(grid, base):
    n = int(grid.find("Topology").get("NumberOfElements"))
    if grid.find("Topology").get("TopologyType") != "Polyvertex":
        failures.append("topology is not Polyvertex")
    names = set()
    for item in grid.iter("DataItem"):
        path, dataset = item.text.strip().split(":", 1)
        dims = [int(x) for x in item.get("Dimensions").split()]
        with h5py.File(os.path.join(base, path), "r") as h:
            if dataset not in h:
                failures.append("%s: no dataset %s" % (path, dataset))
                continue
            d = h[dataset]
            if list(d.shape) != dims:
                failures.append("%s:%s has shape %s, the sidecar says %s" % (path, dataset, d.shape, dims))
            want = types.get((item.get("NumberType"), item.get("Precision")))
            if want is None or d.dtype != want:
                failures.append("%s:%s is %s, the sidecar says %s/%s"
                                % (path, dataset, d.dtype, item.get("NumberType"), item.get("Precision")))
        if dims[0] != n:
            failures.append("%s: %d rows for %d particles" % (dataset, dims[0], n))
        names.add(dataset.split("/")[-1])
    for required in ("position", "radius", "velocity", "mean_velocity", "flags", "id"):
        if required not in names:
            failures.append("no %s in the grid" % required)
    return float(grid.find("Time").get("Value"))


h5 = sorted(glob.glob(os.path.join(directory, "snapshot_*.h5")))
sidecars = sorted(glob.glob(os.path.join(directory, "snapshot_*.xmf")))
if len(h5) == 0 or len(sidecars) != len(h5):
    failures.append("%d snapshots, %d sidecars" % (len(h5), len(sidecars)))
for path in sidecars:
    grids = ET.parse(path).getroot().findall("./Domain/Grid")
    if len(grids) != 1:
        failures.append("%s: %d grids" % (path, len(grids)))
    else:
        check_grid(grids[0], directory)
series = ET.parse(os.path.join(directory, "snapshots.xmf")).getroot()
collection = series.find("./Domain/Grid")
if collection is None or collection.get("CollectionType") != "Temporal":
    failures.append("snapshots.xmf has no temporal collection")
else:
    times = [check_grid(g, directory) for g in collection.findall("Grid")]
    if len(times) != len(h5):
        failures.append("snapshots.xmf: %d grids for %d snapshots" % (len(times), len(h5)))
    if any(b <= a for a, b in zip(times, times[1:])):
        failures.append("snapshots.xmf: times not increasing: %s" % times)
# LAMMPS-style text dumps (DEM/Output/Text dump): the same particles as the HDF5 snapshot
dumps = sorted(glob.glob(os.path.join(directory, "snapshot_*.dump")))
for path in dumps:
    with open(path) as f:
        lines = f.read().splitlines()
    head = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[head + 1])
    columns = lines[head + 6].split()[2:]
    rows = np.array([[float(x) for x in line.split()] for line in lines[head + 7:head + 7 + n]])
    col = {c: k for k, c in enumerate(columns)}
    with h5py.File(path[:-5] + ".h5", "r") as h:
        p = h["particles"]
        if rows.shape[0] != p["id"].shape[0]:
            failures.append("%s: %d atoms, the snapshot has %d" % (path, rows.shape[0], p["id"].shape[0]))
            continue
        checks = [(rows[:, col["id"]] - 1, p["id"][()]),
                  (rows[:, [col["x"], col["y"], col["z"]]], p["position"][()]),
                  (rows[:, [col["vxm"], col["vym"], col["vzm"]]], p["mean_velocity"][()]),
                  (rows[:, col["radius"]], p["radius"][()])]
        for a, b in checks:
            if not np.allclose(a, b, rtol=1e-15, atol=1e-18):
                failures.append("%s differs from its snapshot" % path)
                break
        types = rows[:, col["type"]]
        fixed = (p["flags"][()] & 1) != 0
        if np.any((types == 1) == fixed):
            failures.append("%s: types do not match the wall flags" % path)
if sidecars and not dumps:
    print("(no text dumps)")

if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
print("%d XDMF sidecars and the time series describe their snapshots; %d text dumps match them"
      % (len(sidecars), len(dumps)))
