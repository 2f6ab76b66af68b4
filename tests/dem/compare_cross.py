#!/usr/bin/python3
"""Checks of lammps_cross_test.sh: granflow and LAMMPS, the same ring from the same state.

- torque on the rotating walls, mean over shear time 0.005-0.02 s: within 2 % (the codes differ
  in the tangential spring history, which LAMMPS starts at zero, and in the Coulomb limit while
  the damped normal force is attractive; seen 0.3 % in the longer study);
- coarse-grained pressure p and shear stress tau at t = 0.02 s, averaged over the nodes inside
  the packing (phi > 0.3): within 2 % and 3 %; the volume fraction within 0.5 %
  (seen: torque 0.26 %, p 0.60 %, tau 0.38 %, phi 0.002 %);
- omega(r, z) = u_theta/(2 pi r f) of the time-averaged velocities at the same nodes: mean
  absolute difference <= 0.005, largest <= 0.03 (seen 0.0011 and 0.0063);
- the LAMMPS dumps carried time-averaged velocities into cg (cg_summary.json)."""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from granflow_io import read_csv as table  # noqa: E402

work = sys.argv[1]


failures = []


def check(what, value, reference, tolerance):
    rel = abs(value / reference - 1)
    ok = rel <= tolerance
    print("%-40s granflow %.6g  LAMMPS %.6g  rel. difference %.4f (tolerance %.3f) %s"
          % (what, reference, value, rel, tolerance, "ok" if ok else "FAILED"))
    if not ok:
        failures.append(what)


g = table(os.path.join(work, "ring", "torque.csv"))
m = (g["shear_time"] >= 0.005) & (g["shear_time"] <= 0.02 + 1e-9)
torque_g = np.mean(g["torque_rotating_full_cell"][m])
dt = float(next(l.split()[1] for l in open(os.path.join(work, "lammps", "in.granflow"))
                if l.startswith("timestep")))
lam = np.loadtxt(os.path.join(work, "lammps", "torque_lammps.txt"), comments="#", ndmin=2)
t = lam[:, 0] * dt
ml = (t >= 0.005 - 1e-9) & (t <= 0.02 + 1e-9)
torque_l = np.mean(lam[ml, 1])
if abs(torque_g) < 1e-6:
    failures.append("no torque on the rotating walls (%g N m)" % torque_g)
check("torque on the rotating walls [N m]", torque_l, torque_g, 0.02)

cg_g = table(os.path.join(work, "cg_ring", "cg_fields.csv"))
cg_l = table(os.path.join(work, "cg_lammps", "cg_fields.csv"))
inside = (cg_g["phi"] > 0.3) & (cg_l["phi"] > 0.3)
if inside.sum() < 50:
    failures.append("too few nodes inside the packing: %d" % inside.sum())
check("mean volume fraction", np.mean(cg_l["phi"][inside]), np.mean(cg_g["phi"][inside]), 0.005)
check("mean pressure p [Pa]", np.mean(cg_l["p"][inside]), np.mean(cg_g["p"][inside]), 0.02)
check("mean shear stress tau [Pa]", np.mean(cg_l["tau"][inside]), np.mean(cg_g["tau"][inside]), 0.03)

# the flow field itself: omega = u_theta / (2 pi r f) from the time-averaged velocities
d_omega = np.abs(cg_l["omega"][inside] - cg_g["omega"][inside])
mean_omega = np.mean(np.abs(cg_g["omega"][inside]))
print("omega/Omega: mean |difference| %.5f, largest %.5f (mean |omega| %.3f; tolerances 0.005, 0.03)"
      % (np.mean(d_omega), np.max(d_omega), mean_omega))
if not (mean_omega > 0.1 and np.mean(d_omega) <= 0.005 and np.max(d_omega) <= 0.03):
    failures.append("omega fields differ")

with open(os.path.join(work, "cg_lammps", "cg_summary.json")) as f:
    s = json.load(f)
if s.get("snapshots_with_time_averaged_velocity", 0) < 1:
    failures.append("the LAMMPS dumps gave no time-averaged velocities")

if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
print("granflow and LAMMPS agree")
