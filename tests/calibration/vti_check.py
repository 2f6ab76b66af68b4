#!/usr/bin/env python3
"""cg_fields.vti is a readable VTK XML image: the extent matches the grid of cg_fields.csv, every
array decodes (UInt32 byte count + Float64 values, base64) to the CSV column (10 printed digits),
and a node undefined in the CSV is NaN in the image too (not 0; CoarseGraining.VtiKeepsValuesAndNaN
checks that on a grid that has such nodes).
    python3 vti_check.py CG_DIR"""
import base64
import os
import struct
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import granflow_io as gio  # noqa: E402

cg = sys.argv[1]
csv = gio.read_csv(os.path.join(cg, "cg_fields.csv"))
root = ET.parse(os.path.join(cg, "cg_fields.vti")).getroot()
assert root.get("type") == "ImageData" and root.get("byte_order") == "LittleEndian", root.attrib
image = root.find("ImageData")
e = [int(x) for x in image.get("WholeExtent").split()]
n_nodes = (e[1] + 1) * (e[3] + 1)
assert n_nodes == len(csv), (e, len(csv))
arrays = {}
for a in image.iter("DataArray"):
    raw = base64.b64decode("".join(a.text.split()))
    (n_bytes,) = struct.unpack("<I", raw[:4])
    values = np.frombuffer(raw[4:4 + n_bytes], dtype="<f8")
    assert len(raw) - 4 == n_bytes, (a.get("Name"), len(raw), n_bytes)
    arrays[a.get("Name")] = values.reshape(-1, int(a.get("NumberOfComponents")))
checked, nan_nodes = 0, 0
for name, values in arrays.items():
    if name == "velocity" or name not in csv:
        continue
    column = csv[name]
    v = values[:, 0]
    # the CSV prints 10 significant digits
    close = np.isclose(v, column, rtol=1e-9, atol=0) | (np.isnan(v) & np.isnan(column))
    assert close.all(), (name, np.flatnonzero(~close)[:5])
    nan_nodes += int(np.isnan(v).sum())
    checked += 1
assert checked >= 20, f"only {checked} arrays matched CSV columns"
print(f"cg_fields.vti: {len(arrays)} arrays, {checked} equal to cg_fields.csv, "
      f"{nan_nodes} NaN values kept on {n_nodes} nodes")
