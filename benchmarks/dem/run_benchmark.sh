#!/bin/bash
# granflow vs LAMMPS on the same dense sheared bed (~11,000 spheres + rough bottom), same contact
# law (linear spring-dashpot, tangential history, Coulomb friction), dt and skin.
# Prints particle-steps per second of both, 1 and 2 threads, and the ratio; also granflow with
# liquid bridges and migration on against LAMMPS dry.
#   bash benchmarks/dem/run_benchmark.sh BUILD_DIR [STEPS]
set -eu
build=${1:-build}
steps=${2:-2000}
work=$(mktemp -d)
if ! command -v lmp > /dev/null; then
  echo "run_benchmark: LAMMPS (lmp) not found; install it with" >&2
  echo "  scripts/install_dependencies.sh --benchmarks   (Debian package lammps)" >&2
  exit 1
fi
"$build/dem_benchmark" "$work" "$steps" | tee "$work/granflow.txt"
cd "$work"
lammps_rate() { # processes (Debian's LAMMPS has no OPENMP package: parallel runs use MPI)
  local log="lammps_$1.log"
  if [ "$1" -gt 1 ]; then
    mpirun --allow-run-as-root --oversubscribe -np "$1" lmp -in bench.in -log "$log" > /dev/null
  else
    lmp -in bench.in -log "$log" > /dev/null
  fi
  # "Loop time of T on P procs for N steps with M atoms"
  awk '/^Loop time of/ {print $9 * $12 / $4}' "$log"
}
l1=$(lammps_rate 1)
l2=$(lammps_rate 2)
g1=$(awk '/^granflow threads=1/ {sub("particle_steps_per_s=", "", $NF); print $NF}' granflow.txt)
g2=$(awk '/^granflow threads=2/ {sub("particle_steps_per_s=", "", $NF); print $NF}' granflow.txt)
w1=$(awk '/^granflow-wet threads=1/ {sub("particle_steps_per_s=", "", $NF); print $NF}' granflow.txt)
w2=$(awk '/^granflow-wet threads=2/ {sub("particle_steps_per_s=", "", $NF); print $NF}' granflow.txt)
# bc does not read 6.8e+05; awk does
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {print a / b}'; }
printf "\n%-10s %8s %22s %22s %8s\n" code threads "granflow p-steps/s" "LAMMPS p-steps/s" ratio
printf "%-10s %8d %22.4g %22.4g %8.2f\n" dry 1 "$g1" "$l1" "$(ratio "$g1" "$l1")"
printf "%-10s %8d %22.4g %22.4g %8.2f\n" dry 2 "$g2" "$l2" "$(ratio "$g2" "$l2")"
# wet: granflow with Willett bridges and liquid migration vs LAMMPS dry (target >= 0.8)
printf "%-10s %8d %22.4g %22.4g %8.2f\n" wet 1 "$w1" "$l1" "$(ratio "$w1" "$l1")"
printf "%-10s %8d %22.4g %22.4g %8.2f\n" wet 2 "$w2" "$l2" "$(ratio "$w2" "$l2")"
echo "(wet: granflow with liquid bridges and migration against LAMMPS dry; work files in $work)"
