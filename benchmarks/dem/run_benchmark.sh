#!/bin/bash
# granflow vs LAMMPS on the same dense sheared bed (~11,000 spheres + rough bottom), same contact
# law (linear spring-dashpot, tangential history, Coulomb friction), dt and skin.
# Prints particle-steps per second of both (the median of REPEATS runs each), 1 and 2
# threads/ranks, and the ratio; also granflow with liquid bridges and migration on against
# LAMMPS dry. Particle-steps count every atom, free and wall, in both codes.
# LAMMPS runs as its users would: MPI ranks on a balanced grid (`processors * * 1`, the bed is
# thin in z); its timing breakdown is checked for imbalance (Pair min/max over ranks).
# The machine must be quiet: the script refuses to run when the 1-minute load average exceeds
# 0.5 per core (FORCE=1 runs anyway and marks the output), and prints uptime before and after.
#   bash benchmarks/dem/run_benchmark.sh BUILD_DIR [STEPS] [REPEATS]
# DEM_BENCHMARK_DIR=DIR keeps the settled bed (and LAMMPS' files) in DIR: a second run with the
# same DIR, e.g. with another build, times the same bed.
set -eu
build=$(cd "${1:-build}" && pwd)
steps=${2:-2000}
repeats=${3:-3}
work=${DEM_BENCHMARK_DIR:-$(mktemp -d)}
mkdir -p "$work"
work=$(cd "$work" && pwd)
if ! command -v lmp > /dev/null; then
  echo "run_benchmark: LAMMPS (lmp) not found; install it with" >&2
  echo "  scripts/install_dependencies.sh   (Debian package lammps)" >&2
  exit 1
fi
# shellcheck source=../require_quiet.sh
source "$(dirname "${BASH_SOURCE[0]}")/../require_quiet.sh"

"$build/dem_benchmark" "$work" "$steps" "$repeats" | tee "$work/granflow.txt"
cd "$work"
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
lammps_rates() { # ranks (Debian's LAMMPS has no OPENMP package: parallel runs use MPI)
  for k in $(seq 1 "$repeats"); do
    local log="lammps_$1_$k.log"
    if [ "$1" -gt 1 ]; then
      mpirun --allow-run-as-root --oversubscribe -np "$1" lmp -in bench.in -log "$log" > /dev/null
    else
      lmp -in bench.in -log "$log" > /dev/null
    fi
    # "Loop time of T on P procs for N steps with M atoms"
    awk '/^Loop time of/ {print $9 * $12 / $4}' "$log"
  done
}
imbalance() { # the Pair line of the last log of $1 ranks: min and max time over the ranks
  awk '/^Pair +\|/ {print "Pair min " $3 " s, max " $7 " s"}' "lammps_$1_$repeats.log"
}
l1=$(lammps_rates 1 | median)
l2=$(lammps_rates 2 | median)
rate() { awk -v key="$1" '$1 == key && $2 == "threads='"$2"'" {sub("particle_steps_per_s=", "", $NF); print $NF}' granflow.txt | median; }
g1=$(rate granflow 1)
g2=$(rate granflow 2)
w1=$(rate granflow-wet 1)
w2=$(rate granflow-wet 2)
# bc does not read 6.8e+05; awk does
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {print a / b}'; }
printf "\nmedians of %d runs of %d steps; particle-steps count free and wall atoms in both codes\n" \
  "$repeats" "$steps"
printf "%-10s %8s %22s %22s %8s\n" case threads "granflow p-steps/s" "LAMMPS p-steps/s" ratio
printf "%-10s %8d %22.4g %22.4g %8.2f\n" dry 1 "$g1" "$l1" "$(ratio "$g1" "$l1")"
printf "%-10s %8d %22.4g %22.4g %8.2f\n" dry 2 "$g2" "$l2" "$(ratio "$g2" "$l2")"
# wet: granflow with Willett bridges and liquid migration vs LAMMPS dry
printf "%-10s %8d %22.4g %22.4g %8.2f\n" wet 1 "$w1" "$l1" "$(ratio "$w1" "$l1")"
printf "%-10s %8d %22.4g %22.4g %8.2f\n" wet 2 "$w2" "$l2" "$(ratio "$w2" "$l2")"
echo "(wet: granflow with liquid bridges and migration against LAMMPS dry; work files in $work)"
echo "LAMMPS 2 ranks, processors * * 1: $(imbalance 2)"
echo "uptime after: $(uptime)"
[ "$quiet" = 1 ] || echo "WARNING: LOADED MACHINE: not a quiet measurement"
