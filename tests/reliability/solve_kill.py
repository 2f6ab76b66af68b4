#!/usr/bin/python3
"""A solve killed with SIGKILL leaves the results of the previous run in its output directory
intact: run once to completion, then re-run into the same directory and SIGKILL it at several
moments (while solving, when it starts writing results, a little later); after every kill each
result file of the first run must still be there, byte for byte, and summary.json must parse.
A last run to completion then replaces them cleanly.

usage: solve_kill.py GRANFLOW PRM WORK_DIR [--set ENTRY=VALUE ...]
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time


def snapshot(directory):
    """The result files of a run directory (not the hidden staging folder) and their bytes."""
    files = {}
    for name in sorted(os.listdir(directory)):
        path = os.path.join(directory, name)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                files[name] = f.read()
    return files


def check_readable(files):
    """summary.json parses and claims convergence; every CSV is rectangular and ends a line."""
    problems = []
    summary = json.loads(files["summary.json"])
    if summary.get("converged") is not True:
        problems.append("summary.json does not say converged")
    for name, content in files.items():
        if not name.endswith(".csv"):
            continue
        rows = [r for r in content.decode().splitlines() if r and not r.startswith("#")]
        width = len(rows[0].split(","))
        for k, row in enumerate(rows[1:], 2):
            cells = row.split(",")
            if len(cells) != width:
                problems.append(f"{name} row {k} has {len(cells)} of {width} columns")
                break
        if not content.endswith(b"\n"):
            problems.append(f"{name} does not end with a newline (truncated?)")
    return problems


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("granflow")
    parser.add_argument("prm")
    parser.add_argument("work")
    parser.add_argument("--set", action="append", default=[], dest="overrides")
    o = parser.parse_args()

    shutil.rmtree(o.work, ignore_errors=True)
    os.makedirs(o.work)
    out = os.path.join(o.work, "run")
    command = [o.granflow, "solve", o.prm, "--set", "Output/Directory=" + out]
    for s in o.overrides:
        command += ["--set", s]

    start = time.monotonic()
    first = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    duration = time.monotonic() - start
    if first.returncode != 0:
        print(first.stdout.decode())
        sys.exit("the first (uninterrupted) solve failed")
    old = snapshot(out)
    problems = check_readable(old)
    if problems:
        sys.exit("the first run's results are not readable: " + "; ".join(problems))
    print(f"first run: {duration:.2f} s, {len(old)} files: {', '.join(old)}")

    staging = os.path.join(out, ".incomplete")
    # Kill moments: fractions of the first run's duration, and when the re-run has staged its
    # first result file (it is writing fields) plus small delays after that.
    moments = [("time", f) for f in (0.25, 0.5, 0.75)] + [("writing", d) for d in (0, 0.02, 0.1)]
    failures = 0
    killed = 0
    for kind, value in moments:
        run = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if kind == "time":
            time.sleep(value * duration)
        else:
            deadline = time.monotonic() + 10 * duration + 10
            while time.monotonic() < deadline and run.poll() is None:
                if os.path.isdir(staging) and any(n.startswith("solution") or n.endswith(".csv")
                                                  for n in os.listdir(staging)):
                    break
                time.sleep(0.002)
            time.sleep(value)
        finished = run.poll() is not None
        if not finished:
            run.send_signal(signal.SIGKILL)
        code = run.wait()
        label = f"kill at {kind} {value}"
        if finished:
            print(f"{label}: the re-run ended (exit {code}) before the kill")
            if code != 0:
                failures += 1
            continue
        now = snapshot(out)
        if "summary.json" in now and now["summary.json"] != old["summary.json"]:
            # summary.json is moved in last: the re-run had committed and was only exiting
            problems = check_readable(now)
            print(f"{label}: the re-run had committed its results before the kill" +
                  (f"; FAIL: {problems}" if problems else ""))
            failures += bool(problems)
            old = now  # the results the next kills must keep
            continue
        if "summary.json" not in now:
            # killed while moving the staged files in: no summary.json, every file whole
            problems = [n for n in now if n.endswith(".csv") and n in old and
                        not now[n].endswith(b"\n")]
            print(f"{label}: killed while moving the results in (no summary.json)" +
                  (f"; FAIL: truncated {problems}" if problems else ", all files whole"))
            failures += bool(problems)
            continue
        killed += 1
        bad = [n for n in old if now.get(n) != old[n]]
        extra = [n for n in now if n not in old]
        try:
            bad += check_readable(now)
        except (KeyError, ValueError) as e:
            bad.append(f"summary.json unreadable: {e}")
        if bad or extra:
            failures += 1
            print(f"FAIL {label}: changed or unreadable {bad}, new files {extra}")
        else:
            staged = sorted(os.listdir(staging)) if os.path.isdir(staging) else []
            print(f"ok   {label}: all {len(old)} earlier result files intact "
                  f"(the killed run had staged {len(staged)} files)")

    final = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if final.returncode != 0 or os.path.exists(staging):
        failures += 1
        print("FAIL: the run after the kills did not end cleanly:\n" + final.stdout.decode())
    else:
        new = snapshot(out)
        stale = [n for n in new if n not in old] + [n for n in old if n not in new]
        problems = check_readable(new) + [f"file set changed: {stale}"] * bool(stale)
        if problems:
            failures += 1
            print("FAIL after the kills: " + "; ".join(problems))
        else:
            print("a complete run after the kills replaced the results cleanly")
    if killed < 3:
        failures += 1
        print(f"FAIL: only {killed} of {len(moments)} re-runs could be killed in time")
    print(f"{killed} kills, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
