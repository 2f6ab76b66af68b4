#!/usr/bin/python3
"""Table-driven bad-input test: every malformed parameter file, value or option in the table
must make granflow exit with the expected code (2 = bad input), with a message that names the
entry, within a timeout, and without leaving a result that looks complete.

usage: bad_input.py GRANFLOW TABLE SOURCE_DIR WORK_DIR [--timeout S] [--only NAME] [--jobs N]

Table format (tests/reliability/bad_input_cases.txt): one case per line,
    name | exit code | regular expression (Python re, searched in stdout+stderr) | arguments
the arguments are split like a shell command line (shlex) and passed to GRANFLOW. Placeholders:
@PRM@ the shipped parameter_files/, @DATA@ tests/reliability/data/, @OUT@ the case's own empty
working directory (the command runs in it, so relative output directories land there too).
"""
import argparse
import concurrent.futures
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

# Files whose presence marks a finished run of some command.
RESULT_MARKERS = {"summary.json", "cg_summary.json", "calibration.json", "comparison.json",
                  "refinement.csv", "shear_band.csv", "sweep.csv", "surface_band.csv",
                  "cg_fields.csv", "liquid_front.csv", "energy.csv"}


def read_table(path):
    cases = []
    with open(path) as table:
        for number, line in enumerate(table, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            fields = [f.strip() for f in line.split(" | ", 3)]
            if len(fields) != 4:
                sys.exit(f"{path}:{number}: expected 'name | exit | regex | arguments'")
            name, code, regex, arguments = fields
            cases.append((number, name, int(code), regex, arguments))
    names = [c[1] for c in cases]
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        sys.exit(f"{path}: duplicate case names {sorted(duplicates)}")
    return cases


def looks_complete(directory):
    found = []
    for root, _, files in os.walk(directory):
        found += [os.path.join(root, f) for f in files if f in RESULT_MARKERS]
    return found


def run_case(case, granflow, source, work, timeout):
    _, name, expected, regex, arguments = case
    out = os.path.join(work, name)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    substitutions = {"@PRM@": os.path.join(source, "parameter_files"),
                     "@DATA@": os.path.join(source, "tests", "reliability", "data"),
                     "@OUT@": out}
    args = []
    for a in shlex.split(arguments):
        for key, value in substitutions.items():
            a = a.replace(key, value)
        args.append(a)
    start = time.monotonic()
    try:
        run = subprocess.run([granflow] + args, cwd=out, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, timeout=timeout)
    except subprocess.TimeoutExpired:
        return [f"no answer within {timeout} s (hang?)"], "", time.monotonic() - start
    elapsed = time.monotonic() - start
    text = run.stdout.decode(errors="replace")
    with open(os.path.join(out, "output.log"), "w") as log:
        log.write(text)
    problems = []
    code = run.returncode
    if code < 0:
        problems.append(f"killed by signal {-code} (crash)")
    elif code == 1:
        problems.append("exit code 1 (internal error), expected a user-facing error")
    if code != expected:
        problems.append(f"exit code {code}, expected {expected}")
    if not re.search(regex, text):
        problems.append(f"the message does not match /{regex}/")
    complete = looks_complete(out)
    if complete:
        problems.append("left result files that look complete: " + ", ".join(complete))
    return problems, text, elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("granflow")
    parser.add_argument("table")
    parser.add_argument("source")
    parser.add_argument("work")
    parser.add_argument("--timeout", type=float, default=120,
                        help="seconds per case before it counts as a hang")
    parser.add_argument("--only", help="run the one case of this name")
    parser.add_argument("--jobs", type=int, default=2, help="cases run at the same time")
    o = parser.parse_args()

    cases = read_table(o.table)
    if o.only:
        cases = [c for c in cases if c[1] == o.only]
    os.makedirs(o.work, exist_ok=True)
    failures = 0
    commands = set()
    total = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=o.jobs) as pool:
        results = list(pool.map(lambda c: run_case(c, os.path.abspath(o.granflow),
                                                   os.path.abspath(o.source),
                                                   os.path.abspath(o.work), o.timeout), cases))
    for case, (problems, text, elapsed) in zip(cases, results):
        commands.add(shlex.split(case[4])[0] if case[4] else "")
        first = text.strip().splitlines()[-1] if text.strip() else "(no output)"
        if problems:
            failures += 1
            print(f"FAIL {case[1]} (table line {case[0]}, {elapsed:.1f} s): " +
                  "; ".join(problems))
            print("     output: " + text.strip().replace("\n", "\n             "))
        else:
            print(f"ok   {case[1]} ({elapsed:.1f} s): {first}")
    print(f"{len(cases) - failures}/{len(cases)} bad-input cases pass "
          f"({len(commands)} commands, {time.monotonic() - total:.1f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
