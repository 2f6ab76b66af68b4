#!/usr/bin/env python3
"""Reduce a run's summary.json to the entries a golden reference compares.

Golden references (tests/golden/<case>/summary.json) hold the deterministic results of a run:
everything but wall times, timings and the build record. With --like REF the output keeps
exactly the keys of REF (a key missing from the run is an error), so a run may report more
than its reference without failing; without --like the volatile keys are dropped (used by
regenerate.sh to write a new reference).
"""
import argparse
import json
import sys

# Keys that change from run to run (times) or from build to build (the build record).
VOLATILE = {"wall_time_s", "timings_s", "granflow_version", "git_hash"}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("summary", help="summary.json of the run")
    parser.add_argument("--like", help="reference summary.json whose keys to keep")
    parser.add_argument("--out", required=True, help="filtered JSON to write")
    args = parser.parse_args()
    with open(args.summary) as f:
        run = json.load(f)
    if args.like:
        with open(args.like) as f:
            keys = list(json.load(f).keys())
        missing = [k for k in keys if k not in run]
        if missing:
            sys.exit(f"golden_filter: {args.summary} lacks the reference keys {missing}")
    else:
        keys = [k for k in run if k not in VOLATILE]
    with open(args.out, "w") as f:
        f.write(json.dumps({k: run[k] for k in sorted(keys)}, indent=2) + "\n")


if __name__ == "__main__":
    main()
