#!/usr/bin/env bash
# DEM cost over system size: the dense sheared bed of dem_benchmark.cc in k x k tiled periodic
# boxes, ~1e3 to ~1e5 particles, on 1 and 2 threads (dem_scaling.cc). Prints the time per
# particle-step of every size and its spread (target: max/min <= 1.5 per thread count).
#
#   benchmarks/dem/scaling.sh [BUILD_DIR] [STEPS]        (default: build, 1000 steps)
#
# Environment: DEM_SCALING_TILES (default "1 2 3 5 7 10"), DEM_SCALING_THREADS (default "1 2").
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
steps=${2:-1000}
tiles=${DEM_SCALING_TILES:-"1 2 3 5 7 10"}
threads=${DEM_SCALING_THREADS:-"1 2"}
out=$(mktemp -d)
echo "load before: $(uptime)"
for t in $threads; do
  # shellcheck disable=SC2086
  "$build/dem_scaling" "$steps" "$t" $tiles | tee -a "$out/scaling.txt"
done
echo "load after:  $(uptime)"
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
    print(f"threads {t}: time per particle-step max/min = {max(ns) / min(ns):.2f} (target <= 1.5)")
PY
echo "(raw: $out/scaling.txt)"
