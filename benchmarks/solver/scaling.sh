#!/usr/bin/env bash
# Continuum scaling benchmark: split_bottom_dry (parameter_files/split_bottom_dry.prm) in full
# Navier-Stokes mode (Mode = full) from ~1e4 to ~1e6 DoFs, on 1 and 2 MPI ranks. Prints one row
# per (mesh, ranks): DoFs, wall time, solver time, user CPU time and peak memory summed over all
# ranks (GNU time %U and max RSS per rank), Newton (+Picard) steps, linear iterations per
# nonlinear step, time per DoF per nonlinear step, and the speedup of 2 ranks over 1. Results also
# go to scaling.csv.
#
#   benchmarks/solver/scaling.sh [BUILD_DIR] [RANKS ...]        (default: build, ranks 1 2)
#
# Environment:
#   SCALING_CASES   space-separated "radial:vertical:global_refinements" coarse meshes
#                   (default below: ~1.3e4, 5e4, 2e5, 1.1e6 DoFs)
#   SCALING_OUTPUT  output directory (default BUILD_DIR/benchmark_scaling)
#   SCALING_REUSE=1 keep runs whose summary.json and memory record exist (rebuild the table only)
#   SCALING_EXTRA   extra "--set ..." arguments for every run (e.g. "--set Output/Write HDF5=false")
#
# Targets (issue 8): time per DoF per Newton step within 2x over the range, bounded linear
# iterations, 2 ranks >= 1.6x faster than 1 on the largest mesh, memory < 8 GB at 1e6 DoFs.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
shift || true
ranks_list=("$@")
[ ${#ranks_list[@]} -eq 0 ] && ranks_list=(1 2)
granflow=$build/granflow
out=${SCALING_OUTPUT:-$build/benchmark_scaling}
cases=${SCALING_CASES:-"48:20:0 48:20:1 48:20:2 56:23:3"}
extra=${SCALING_EXTRA:-}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
py=/usr/bin/python3

echo "load before: $(uptime)"
for c in $cases; do
  IFS=: read -r nr nz gr <<< "$c"
  for np in "${ranks_list[@]}"; do
    tag=r${nr}_z${nz}_g${gr}_np${np}
    dir=$out/$tag
    if [ "${SCALING_REUSE:-0}" = 1 ] && [ -f "$dir/summary.json" ] && [ -f "$out/$tag.mem.0" ]; then
      continue
    fi
    rm -f "$out/$tag".mem.*
    # Each rank under its own GNU time: user CPU seconds and peak RSS of every rank, summed below.
    # shellcheck disable=SC2086
    mpirun --oversubscribe -np "$np" bash -c \
      'exec /usr/bin/time -f "%U %M" -o "$0.${OMPI_COMM_WORLD_RANK:-0}" "$@"' "$out/$tag.mem" \
      "$granflow" solve "$root/parameter_files/split_bottom_dry.prm" --set "Flow model=full" \
      --set "Mesh/Radial cells=$nr" --set "Mesh/Vertical cells=$nz" \
      --set "Mesh/Global refinements=$gr" --set "Output/Directory=$dir" --set Output/Quiet=true \
      $extra > "$out/$tag.log" 2>&1 || {
      echo "run $tag failed (log: $out/$tag.log)" >&2
      tail -5 "$out/$tag.log" >&2
      exit 1
    }
  done
done
echo "load after:  $(uptime)"

"$py" - "$out" "$cases" "${ranks_list[@]}" <<'PY'
import csv, glob, json, sys
out, cases, ranks = sys.argv[1], sys.argv[2].split(), [int(r) for r in sys.argv[3:]]
rows = []
for c in cases:
    nr, nz, gr = c.split(":")
    for np in ranks:
        tag = f"r{nr}_z{nz}_g{gr}_np{np}"
        s = json.load(open(f"{out}/{tag}/summary.json"))
        conv = list(csv.DictReader(line for line in open(f"{out}/{tag}/convergence.csv")
                                    if not line.startswith("#")))
        records = [open(f).read().split() for f in glob.glob(f"{out}/{tag}.mem.*")]
        mem = sum(int(rec[-1]) for rec in records)
        # user CPU seconds of all ranks (older records hold the peak RSS only)
        cpu = sum(float(rec[-2]) for rec in records) if all(len(rec) >= 2 for rec in records) \
            else float("nan")
        # one linear solve per nonlinear step, plus the initial Stokes solve
        steps = s["newton_iterations"] + s["picard_iterations"]
        solves = steps + 1
        solve_time = float(conv[-1]["time_s"])
        rows.append(dict(mesh=f"{nr}x{nz}/g{gr}", ranks=np, n_dofs=s["n_dofs"],
                         n_cells=s["n_cells"], wall_s=s["wall_time_s"], solve_s=solve_time,
                         peak_MB=mem / 1024, cpu_s=cpu, newton=s["newton_iterations"],
                         picard=s["picard_iterations"], linear_total=s["linear_iterations_total"],
                         linear_per_step=s["linear_iterations_total"] / solves,
                         us_per_dof_step=1e6 * solve_time / (s["n_dofs"] * solves),
                         torque=s["torque_rotating_Nm"]))
wall1 = {r["mesh"]: r["wall_s"] for r in rows if r["ranks"] == 1}
hdr = ("mesh", "ranks", "n_dofs", "wall_s", "solve_s", "cpu_s", "peak_MB", "newton", "picard",
       "lin/step", "us/dof/step", "speedup")
fmt = "%-12s %5s %9s %9s %9s %9s %9s %6s %6s %8s %11s %7s"
print(fmt % hdr)
for r in rows:
    sp = wall1[r["mesh"]] / r["wall_s"] if r["mesh"] in wall1 else float("nan")
    r["speedup_vs_1_rank"] = sp
    print(fmt % (r["mesh"], r["ranks"], r["n_dofs"], "%.1f" % r["wall_s"], "%.1f" % r["solve_s"],
                 "%.1f" % r["cpu_s"], "%.0f" % r["peak_MB"], r["newton"], r["picard"], "%.1f" % r["linear_per_step"],
                 "%.2f" % r["us_per_dof_step"], "%.2f" % sp))
with open(f"{out}/scaling.csv", "w") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
for np in ranks:
    t = [r["us_per_dof_step"] for r in rows if r["ranks"] == np]
    lin = [r["linear_per_step"] for r in rows if r["ranks"] == np]
    print(f"ranks {np}: time/DoF/step max/min = {max(t) / min(t):.2f} (target <= 2); "
          f"linear iterations per step {min(lin):.1f}..{max(lin):.1f}")
print("us/dof/step: solver time (Stokes start + Picard + Newton, incl. assembly, AMG setup, "
      "line search) / (DoFs * linear solves); wall_s also has mesh, setup, band fits and output; "
      "cpu_s: user CPU seconds of the whole run summed over ranks (GNU time %U); peak_MB: sum over ranks of max RSS; speedup: wall(1 rank) / wall")
print(f"table: {out}/scaling.csv")
PY
