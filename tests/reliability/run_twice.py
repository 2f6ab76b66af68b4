#!/usr/bin/python3
"""Determinism: run the same granflow command twice, each into its own output directory, and
require bitwise-identical results: every number of summary.json (except wall-clock times)
equal as a double, and the listed files byte for byte.

usage: run_twice.py WORK_DIR --dir-entry ENTRY [--files F ...] -- COMMAND...
  ENTRY     the parameter that names the output directory (e.g. Output/Directory); the runs go
            to WORK_DIR/run_1 and WORK_DIR/run_2 via --set ENTRY=...
  COMMAND   the command line (e.g. mpirun -np 2 granflow solve FILE.prm --set ...)
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

# Wall-clock measurements and paths differ between two identical runs by nature.
NOT_COMPARED = ("wall_time", "timings_s", "elapsed", "seconds_per", "steps_per_s", "directory",
                "date", "host")


def numbers(tree, prefix=""):
    """Flatten a JSON tree to {path: value} for numbers, booleans and strings."""
    flat = {}
    if isinstance(tree, dict):
        for key, value in tree.items():
            flat.update(numbers(value, f"{prefix}{key}/"))
    elif isinstance(tree, list):
        for k, value in enumerate(tree):
            flat.update(numbers(value, f"{prefix}{k}/"))
    else:
        flat[prefix.rstrip("/")] = tree
    return flat


def main():
    if "--" not in sys.argv:
        sys.exit(__doc__)
    split = sys.argv.index("--")
    parser = argparse.ArgumentParser()
    parser.add_argument("work")
    parser.add_argument("--dir-entry", required=True)
    parser.add_argument("--files", nargs="*", default=[])
    o = parser.parse_args(sys.argv[1:split])
    command = sys.argv[split + 1:]

    shutil.rmtree(o.work, ignore_errors=True)
    os.makedirs(o.work)
    summaries = []
    for k in (1, 2):
        out = os.path.join(o.work, f"run_{k}")
        start = time.monotonic()
        run = subprocess.run(command + ["--set", f"{o.dir_entry}={out}"], cwd=o.work,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        print(f"run {k}: exit {run.returncode}, {time.monotonic() - start:.2f} s")
        if run.returncode != 0:
            print(run.stdout.decode())
            return 1
        with open(os.path.join(out, "summary.json")) as f:
            summaries.append(numbers(json.load(f)))

    failures = []
    first, second = summaries
    compared = 0
    for key in sorted(set(first) | set(second)):
        if any(word in key for word in NOT_COMPARED):
            continue
        a, b = first.get(key), second.get(key)
        compared += 1
        # == on doubles: bitwise up to the sign of zero; repr shows all 17 digits if they differ
        both_nan = isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
        if type(a) is not type(b) or (a != b and not both_nan):
            failures.append(f"summary.json {key}: {a!r} != {b!r}")
    for name in o.files:
        with open(os.path.join(o.work, "run_1", name), "rb") as f1, \
                open(os.path.join(o.work, "run_2", name), "rb") as f2:
            if f1.read() != f2.read():
                failures.append(f"{name} differs")
    for f in failures:
        print("DIFFERENT: " + f)
    print(f"{compared} summary values and {len(o.files)} files compared: " +
          ("bitwise identical" if not failures else f"{len(failures)} differences"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
