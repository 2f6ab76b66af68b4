# Sourced by the benchmark scripts: refuse to measure on a loaded machine. Sets `quiet` (1 when
# the 1-minute load average is at most 0.5 per core) and prints uptime; exits 3 when loaded
# unless FORCE=1, which measures anyway and marks the output LOADED.
cores=$(nproc)
load=$(cut -d' ' -f1 /proc/loadavg)
quiet=$(awk -v l="$load" -v c="$cores" 'BEGIN {print (l <= 0.5 * c) ? 1 : 0}')
echo "uptime before: $(uptime)"
if [ "$quiet" != 1 ]; then
  if [ "${FORCE:-0}" != 1 ]; then
    echo "$(basename "$0"): load average $load on $cores cores exceeds 0.5 per core: the numbers" >&2
    echo "would not be those of a quiet machine. Wait, or run with FORCE=1 (marked LOADED)." >&2
    exit 3
  fi
  echo "WARNING: LOADED MACHINE (load average $load on $cores cores): not a quiet measurement"
fi
