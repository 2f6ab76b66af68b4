#!/usr/bin/env python3
"""The Newton step criterion at the round-off floor (docs/solver.md, "Numerics").

    round_off_floor.py GRANFLOW PRM WORK [--set ENTRY=VALUE ...]

'Nonlinear solver/Tolerance = 1e-15' is below the round-off floor of the residual ratio on any
machine (on the coarse dry cell it stalls near 1e-12). Asserts:
- reference (default tolerance 1e-9): exit 0, no stage ended by the step criterion;
- tolerance 1e-15, step criterion off (Step tolerance = 0): exit 3, the message gives the size
  of the last Newton update and names 'Nonlinear solver/Step tolerance';
- tolerance 1e-15 and 'Step tolerance residual factor' = 1e6 (the residual guard at 1e-9):
  exit 0, the last stage ends with a 'converged_step' row of convergence.csv whose residual
  ratio is below 1e-9, stages_converged_on_step = 1 in summary.json, and the torque and the
  band centres of shear_band.csv equal the reference to 1e-6 relative (both are converged to
  better than that);
- the same with the default guard (factor 10, i.e. 1e-14): exit 3 (the criterion does not
  accept a residual far above the tolerance).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

GRANFLOW, PRM, WORK = sys.argv[1:4]
EXTRA = sys.argv[4:]
failures = []


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        failures.append(what)


def solve(name, *sets):
    out = os.path.join(WORK, name)
    args = [GRANFLOW, "solve", PRM, *EXTRA, "--set", f"Output/Directory={out}"]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    return p, out


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def close(a, b, rel):
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= rel * max(abs(a), abs(b))


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

p, ref = solve("reference")
if p.returncode != 0:
    print(p.stdout[-3000:], p.stderr[-3000:])
    sys.exit("reference solve failed")
ref_summary = json.load(open(os.path.join(ref, "summary.json")))
check(ref_summary["stages_converged_on_step"] == 0, "reference: no stage ended by the step criterion")

p, _ = solve("off", "Nonlinear solver/Tolerance=1e-15", "Nonlinear solver/Step tolerance=0")
message = p.stderr + p.stdout
check(p.returncode == 3 and "the last Newton update was" in message
      and "'Nonlinear solver/Step tolerance' = 0" in message,
      f"step criterion off: exit {p.returncode}, " + message.strip().splitlines()[-1][:300])

p, out = solve("step", "Nonlinear solver/Tolerance=1e-15",
               "Nonlinear solver/Step tolerance residual factor=1e6")
check(p.returncode == 0, f"step criterion with the guard at 1e-9: exit {p.returncode}")
if p.returncode == 0:
    last = rows(os.path.join(out, "convergence.csv"))[-1]
    summary = json.load(open(os.path.join(out, "summary.json")))
    print(f"  last row: {last['kind']} residual {last['residual']}")
    check(last["kind"] == "converged_step" and float(last["residual"]) < 1e-9,
          "the last stage ends with a converged_step row below 1e-9")
    check(summary["stages_converged_on_step"] == 1, "stages_converged_on_step = 1")
    check(close(summary["torque_rotating_Nm"], ref_summary["torque_rotating_Nm"], 1e-6),
          f"torque {summary['torque_rotating_Nm']} = reference {ref_summary['torque_rotating_Nm']}")
    a = rows(os.path.join(out, "shear_band.csv"))
    b = rows(os.path.join(ref, "shear_band.csv"))
    pairs = [(float(x["R_c"]), float(y["R_c"])) for x, y in zip(a, b) if x["R_c"] and y["R_c"]]
    check(len(a) == len(b) and len(pairs) >= 3 and all(close(x, y, 1e-6) for x, y in pairs),
          f"{len(pairs)} band centres equal the reference to 1e-6")

p, _ = solve("guarded", "Nonlinear solver/Tolerance=1e-15")
check(p.returncode == 3, f"default guard (10 x 1e-15): exit {p.returncode}")

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("round-off floor test ok")
