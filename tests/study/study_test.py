#!/usr/bin/env python3
"""granflow study on the tiny cell, run as a user runs it from the repository root with the
shipped parameter_files/calibrate_and_predict_tiny.prm (2 rates x 2 seeds fitted, one held-out
run at H = 18 mm and 0.7 rev/s, 0.25 s of shear each). WORK gets a copy of parameter_files/.

    study_test.py GRANFLOW SOURCE_DIR WORK

Asserts:
- first invocation: exit 0, study.json status complete, every step (5 dem, 5 cg, calibrate,
  band, predict, compare) done, 0 failed;
- the prediction ran in the held-out run's cell: Filling height 0.018 and Rotation frequency 0.7
  in the solve's parameters.prm (from the held-out cg_summary.json, not the fit runs' 0.015);
- the numbers are finite and physical: max |dR_c| in [0, R_s - R_i = 15 mm], the mean relative
  width error in [0, 5], torque ratio in (0.05, 20), >= 3 heights in 0.1 H .. 0.9 H;
- they agree with the compare outputs: max |dR_c| over 0.1 H .. 0.9 H and the mean relative
  width error recomputed from comparison.csv (1e-9 relative), max_abs_dR_c_diameters =
  max |dR_c| / d with d from the held-out cg_summary.json, the DEM torque recomputed from the
  DEM run's torque.csv (mean |torque_rotating_full_cell| for shear_time >= cg start time, 1e-9
  relative) and the ratio |T_solve| / T_DEM from the solve's summary.json (1e-9), each target
  flag equal to its inequality;
- the coefficient table of study.json is calibrate/calibration.json's; plot_study.py draws
  study.png from it (unless matplotlib is missing);
- second invocation: exit 0, every step reused, no DEM summary.json or cg_summary.json touched
  (modification times unchanged);
- a runs table whose seed of f1_s2 differs from the finished run is refused (exit 2) with a
  message naming the run and 'DEM/Seed', and leaves that run untouched;
- a second study with Study/Exclude runs = f1_s2 and Study/DEM directory = the first study's
  dem/: exit 0, no step for f1_s2, every DEM run reused and untouched, excluded_runs recorded.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time

GRANFLOW, SOURCE, WORK = sys.argv[1:4]
PRM = "parameter_files/calibrate_and_predict_tiny.prm"
OUT = os.path.join(WORK, "output", "study_tiny")
RUNS = ["f0.5_s1", "f0.5_s2", "f1_s1", "f1_s2", "heldout_H18"]
HELDOUT = "heldout_H18"
failures = []


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        failures.append(what)


def close(a, b, rel):
    return math.isfinite(a) and math.isfinite(b) and abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def study(*extra):
    t0 = time.time()
    # no calibrate or compare plots (a Python start each); study.png is drawn below
    p = subprocess.run([GRANFLOW, "study", PRM, "--set", "Study/Plot=false", *extra], cwd=WORK,
                       capture_output=True, text=True)
    print(f"granflow study {' '.join(extra)}: exit {p.returncode} in {time.time() - t0:.0f} s")
    return p


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
shutil.copytree(os.path.join(SOURCE, "parameter_files"), os.path.join(WORK, "parameter_files"))

# 1. the whole chain
p = study()
if p.returncode != 0:
    print(p.stdout[-5000:], p.stderr[-5000:])
    sys.exit(f"granflow study failed (exit {p.returncode})")
s = json.load(open(os.path.join(OUT, "study.json")))
check(s["status"] == "complete" and s["failed_steps"] == 0, "study.json: complete, 0 failed steps")
expected = ([f"dem/{r}" for r in RUNS] + [f"cg/{r}" for r in RUNS] +
            ["calibrate", f"band/{HELDOUT}", f"predict/{HELDOUT}/local", f"compare/{HELDOUT}/local"])
check(sorted(s["steps"]) == sorted(expected), f"steps {sorted(s['steps'])}")
for key, step in s["steps"].items():
    check(step["status"] == "done" and step["exit_code"] == 0, f"{key}: done, exit code 0")

# 2. the prediction is in the held-out cell
solve_prm = open(os.path.join(OUT, "predict", HELDOUT, "local", "parameters.prm")).read().split("\n")
values = {l.split("=")[0].split()[-1] + " " + l.split("=")[0].split()[-2]: l.split("=")[1].strip()
          for l in solve_prm if l.strip().startswith("set ") and "=" in l}
check(close(float(values.get("height Filling", "nan")), 0.018, 1e-9),
      f"solve Filling height {values.get('height Filling')} = 0.018")
check(close(float(values.get("frequency Rotation", "nan")), 0.7, 1e-9),
      f"solve Rotation frequency {values.get('frequency Rotation')} = 0.7")

# 3. numbers finite, physical, and those of the compare outputs
r = s["heldout"][HELDOUT]["local"]
cg = json.load(open(os.path.join(OUT, "cg", HELDOUT, "cg_summary.json")))["geometry"]
H, d = cg["H"], cg["mean_diameter"]
table = rows(os.path.join(OUT, "compare", HELDOUT, "local", "comparison.csv"))
window = [t for t in table if 0.1 * H <= float(t["z"]) <= 0.9 * H]
max_dR = max(abs(float(t["dR_c"])) for t in window) * 1e3
mean_rel = sum(float(t["W_relative_error"]) for t in window) / len(window)
print(f"  held-out: max |dR_c| {r['max_abs_dR_c_mm']} mm ({r['max_abs_dR_c_diameters']} d), "
      f"width error {r['mean_relative_width_error']}, torque ratio {r['torque_ratio']}, "
      f"{r['heights_compared']} heights")
check(len(window) >= 3 and r["heights_compared"] == len(window),
      f"{len(window)} heights in 0.1 H .. 0.9 H (study: {r['heights_compared']})")
check(0 <= r["max_abs_dR_c_mm"] <= 15, "max |dR_c| in [0, 15] mm")
check(0 <= r["mean_relative_width_error"] <= 5, "mean relative width error in [0, 5]")
check(0.05 < r["torque_ratio"] < 20, "torque ratio in (0.05, 20)")
check(close(r["max_abs_dR_c_mm"], max_dR, 1e-9), f"max |dR_c| = {max_dR} mm from comparison.csv")
check(close(r["max_abs_dR_c_diameters"], max_dR * 1e-3 / d, 1e-9), "max |dR_c| / d")
check(close(r["mean_relative_width_error"], mean_rel, 1e-9),
      f"mean relative width error = {mean_rel} from comparison.csv")
torque = [abs(float(t["torque_rotating_full_cell"]))
          for t in rows(os.path.join(OUT, "dem", HELDOUT, "torque.csv"))
          if float(t["shear_time"]) >= 0.1]
T_dem = sum(torque) / len(torque)
T_solve = abs(json.load(open(os.path.join(OUT, "predict", HELDOUT, "local", "summary.json")))[
    "torque_rotating_Nm"])
check(close(r["torque_dem_Nm"], T_dem, 1e-9), f"DEM torque {T_dem} N m from torque.csv")
check(close(r["torque_ratio"], T_solve / T_dem, 1e-9), f"torque ratio {T_solve / T_dem}")
targets = r["targets"]
check(targets["R_c_within_1_diameter"] == (max_dR * 1e-3 <= d)
      and targets["width_error_within_20_percent"] == (mean_rel <= 0.2)
      and targets["torque_within_10_percent"] == (abs(T_solve / T_dem - 1) <= 0.1),
      f"target flags {targets}")
cal = json.load(open(os.path.join(OUT, "calibrate", "calibration.json")))
check(s["calibration"]["coefficients"] == cal["coefficients"], "coefficient table copied")
check(os.path.exists(os.path.join(OUT, "calibrate", "calibrated_rheology.prm")),
      "calibrate/calibrated_rheology.prm")

# the summary figure from this study.json (skipped without matplotlib)
code = subprocess.run([sys.executable, os.path.join(SOURCE, "scripts", "plot_study.py"), OUT]).returncode
check(code == 75 or (code == 0 and os.path.getsize(os.path.join(OUT, "study.png")) > 10000),
      f"plot_study.py: exit {code}, study.png written")

# 4. a second invocation re-runs nothing
markers = [os.path.join(OUT, "dem", n, "summary.json") for n in RUNS] + \
          [os.path.join(OUT, "cg", n, "cg_summary.json") for n in RUNS]
before = {m: os.stat(m).st_mtime_ns for m in markers}
p = study()
check(p.returncode == 0, "second invocation: exit 0")
s2 = json.load(open(os.path.join(OUT, "study.json")))
check(all(step["status"] == "reused" for step in s2["steps"].values()),
      "second invocation: every step reused: " +
      ", ".join(k for k, v in s2["steps"].items() if v["status"] != "reused"))
check(all(os.stat(m).st_mtime_ns == t for m, t in before.items()),
      "second invocation: no DEM or cg output rewritten")

# 5. a runs table that disagrees with a finished run is refused, naming run and entry
table = open(os.path.join(WORK, "parameter_files", "calibrate_and_predict_tiny_runs.csv")).read()
changed = table.replace("f1_s2,fit,0.1,1.0,2,", "f1_s2,fit,0.1,1.0,7,")
assert changed != table
with open(os.path.join(WORK, "mismatch_runs.csv"), "w") as f:
    f.write(changed)
p = study("--set", "Study/Runs table=mismatch_runs.csv")
message = p.stderr + p.stdout
check(p.returncode == 2 and "run 'f1_s2'" in message and "'DEM/Seed' = 2" in message
      and "asks for 7" in message, "mismatched seed refused: " + message.strip()[-300:])
check(os.stat(os.path.join(OUT, "dem", "f1_s2", "summary.json")).st_mtime_ns ==
      before[os.path.join(OUT, "dem", "f1_s2", "summary.json")], "f1_s2 untouched")

# 6. a second study on a subset of the same DEM runs: Exclude runs and a shared DEM directory
SUB = os.path.join(WORK, "output", "study_tiny_subset")
p = study("--set", "Study/Output directory=output/study_tiny_subset",
          "--set", "Study/DEM directory=output/study_tiny/dem", "--set", "Study/Exclude runs=f1_s2")
check(p.returncode == 0, f"subset study: exit {p.returncode}")
s3 = json.load(open(os.path.join(SUB, "study.json")))
subset = [n for n in RUNS if n != "f1_s2"]
check(sorted(k for k in s3["steps"] if k.startswith("dem/")) == sorted(f"dem/{n}" for n in subset),
      "subset study: no step for the excluded run")
check(all(s3["steps"][f"dem/{n}"]["status"] == "reused" for n in subset),
      "subset study: every DEM run reused from the shared DEM directory")
check(all(os.stat(m).st_mtime_ns == t for m, t in before.items()),
      "subset study: no DEM output rewritten")
check(s3["excluded_runs"] == ["f1_s2"] and not os.path.exists(os.path.join(SUB, "dem")),
      f"subset study: excluded_runs {s3['excluded_runs']}, no dem/ of its own")
fitted = sorted(os.path.basename(run) for replica in
                json.load(open(os.path.join(SUB, "calibrate", "calibration.json")))["ensemble"][
                    "replica_runs"] for run in replica)
check(fitted == ["f0.5_s1", "f0.5_s2", "f1_s1"], f"subset study: calibrated on {fitted}")

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("study test ok")
