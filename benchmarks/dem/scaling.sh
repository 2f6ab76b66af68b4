#!/usr/bin/env bash
# DEM cost over system size: the dense sheared bed of dem_benchmark.cc in k x k tiled periodic
# boxes, ~1e3 to ~1e6 particles, on 1 and 2 threads (dem_scaling.cc). Prints the time per
# particle-step of every size, its spread over the sizes (target: max/min <= 1.3 per thread
# count) and the 2-thread speedup of every size (target: >= 1.8 from 1e4 particles).
#
#   benchmarks/dem/scaling.sh [BUILD_DIR] [STEPS]        (default: build, 500 steps)
#
# Environment: DEM_SCALING_TILES (default "1 2 3 5 7 10 14 22 31"), DEM_SCALING_THREADS
# (default "1 2"). The machine must be quiet: the script refuses to run when the 1-minute load
# average exceeds 0.5 per core (FORCE=1 runs anyway and marks the output LOADED).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
steps=${2:-500}
tiles=${DEM_SCALING_TILES:-"1 2 3 5 7 10 14 22 31"}
threads=${DEM_SCALING_THREADS:-"1 2"}
out=$(mktemp -d)
# shellcheck source=../require_quiet.sh
source "$(dirname "${BASH_SOURCE[0]}")/../require_quiet.sh"
for t in $threads; do
  # shellcheck disable=SC2086
  "$build/dem_scaling" "$steps" "$t" $tiles | tee -a "$out/scaling.txt"
done
echo "uptime after: $(uptime)"
/usr/bin/python3 - "$out/scaling.txt" <<'PY'
import sys
rows = [dict(kv.split("=", 1) for kv in line.split()) for line in open(sys.argv[1])]
print("\n%8s %10s %8s %7s %6s %9s %14s %12s" % ("tiles", "particles", "threads", "steps", "reps",
                                                 "wall_s", "ns/p-step", "p-steps/s"))
for r in rows:
    ns = float(r["ns_per_particle_step"])
    print("%8s %10s %8s %7s %6s %9s %14.1f %12.3g" % (r["tiles"], r["particles"], r["threads"],
          r["steps"], r["reps"], r["wall"], ns, 1e9 / ns))
for t in sorted({r["threads"] for r in rows}):
    ns = [float(r["ns_per_particle_step"]) for r in rows if r["threads"] == t]
    print(f"threads {t}: time per particle-step max/min = {max(ns) / min(ns):.2f} (target <= 1.3)")
one = {r["tiles"]: float(r["ns_per_particle_step"]) for r in rows if r["threads"] == "1"}
for r in rows:
    if r["threads"] != "1" and r["tiles"] in one:
        print(f"{r['particles']:>10} particles: {r['threads']}-thread speedup "
              f"{one[r['tiles']] / float(r['ns_per_particle_step']):.2f}")
PY
[ "$quiet" = 1 ] || echo "WARNING: LOADED MACHINE: not a quiet measurement"
echo "(raw: $out/scaling.txt)"
