#!/usr/bin/python3
"""Run a command, then assert numbers from its output or from files it wrote.

usage: check_numbers.py [--exit N] [--cwd DIR] [CHECK ...] -- COMMAND [ARG ...]
       check_numbers.py [CHECK ...]                    (no command: check files only)

A QUANTITY is one of
    out:REGEX               the first group of REGEX (Python re) in stdout+stderr
    json:FILE:KEY[.KEY...]  a number in a JSON file (list indices are integers)
    csv:FILE:COLUMN:ROW     a number in a CSV file with a header line (ROW counts data rows,
                            negative from the end; lines starting with '#' are skipped)
CHECKs (repeatable, all are evaluated and every failure is reported):
    --near Q VALUE TOL      |Q - VALUE| <= TOL (TOL ending in '%' is relative to VALUE)
    --max Q BOUND           Q <= BOUND
    --min Q BOUND           Q >= BOUND
    --same Q1 Q2 TOL        |Q1 - Q2| <= TOL (TOL ending in '%' is relative to Q2)
    --match REGEX           stdout+stderr contains REGEX
    --file PATH             PATH exists and is not empty
Exit 0 when the command exited with the expected code (default 0) and every check holds.
"""
import csv
import json
import math
import os
import re
import subprocess
import sys

output = ""


def value(spec):
    kind, _, rest = spec.partition(":")
    if kind == "out":
        m = re.search(rest, output, re.MULTILINE)
        if not m:
            raise ValueError(f"'{rest}' not found in the output")
        return float(m.group(1))
    if kind == "json":
        path, _, keys = rest.rpartition(":")
        with open(path) as f:
            node = json.load(f)
        for key in keys.split("."):
            node = node[int(key)] if isinstance(node, list) else node[key]
        return float(node)
    if kind == "csv":
        path, column, row = rest.rsplit(":", 2)
        with open(path) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        return float(rows[int(row)][column])
    raise ValueError(f"unknown quantity '{spec}'")


def tolerance(tol, reference):
    return abs(reference) * float(tol[:-1]) / 100 if tol.endswith("%") else float(tol)


def main(argv):
    global output
    command = []
    if "--" in argv:
        command = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    expected_exit, cwd, checks = 0, None, []
    arity = {"--near": 3, "--max": 2, "--min": 2, "--same": 3, "--match": 1, "--file": 1}
    k = 0
    while k < len(argv):
        a = argv[k]
        if a == "--exit":
            expected_exit, k = int(argv[k + 1]), k + 2
        elif a == "--cwd":
            cwd, k = argv[k + 1], k + 2
        elif a in arity:
            checks.append((a, argv[k + 1:k + 1 + arity[a]]))
            k += 1 + arity[a]
        else:
            sys.exit(f"check_numbers.py: unknown argument '{a}'")
    if command:
        run = subprocess.run(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
        output = run.stdout
        if run.returncode != expected_exit:
            print(output)
            print(f"FAIL: exit code {run.returncode}, expected {expected_exit}")
            return 1
    failures = 0
    for kind, args in checks:
        try:
            if kind == "--match":
                ok = re.search(args[0], output, re.MULTILINE) is not None
                text = f"output matches '{args[0]}'"
            elif kind == "--file":
                ok = os.path.isfile(args[0]) and os.path.getsize(args[0]) > 0
                text = f"{args[0]} exists and is not empty"
            elif kind == "--near":
                q, ref = value(args[0]), float(args[1])
                tol = tolerance(args[2], ref)
                ok = abs(q - ref) <= tol
                text = f"{args[0]} = {q:.10g}, expected {ref:.10g} +- {tol:.3g}"
            elif kind == "--same":
                q, ref = value(args[0]), value(args[1])
                tol = tolerance(args[2], ref)
                ok = abs(q - ref) <= tol
                text = f"{args[0]} = {q:.10g} vs {args[1]} = {ref:.10g} (tolerance {tol:.3g})"
            else:
                q, bound = value(args[0]), float(args[1])
                ok = q <= bound if kind == "--max" else q >= bound
                text = f"{args[0]} = {q:.6g} {'<=' if kind == '--max' else '>='} {bound:.6g}"
            ok = ok and (kind in ("--match", "--file") or math.isfinite(q))
        except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
            ok, text = False, f"{kind} {' '.join(args)}: {e}"
        print(("ok:   " if ok else "FAIL: ") + text)
        failures += not ok
    if failures:
        print("--- output ---\n" + output)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
