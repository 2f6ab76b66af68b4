#!/bin/bash
# Install the build into a fresh prefix and use it as a user would, from another directory.
# usage: install_test.sh BUILD_DIR WORK_DIR
set -u
build=$1
work=$2
fail() { echo "install test: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "cmake --install failed"; }
bin=$prefix/bin/granflow
share=$prefix/share/granflow
[ -x "$bin" ] || fail "no executable $bin"
for f in scripts/plot_band.py scripts/granflow_io.py parameter_files/split_bottom_dry.prm; do
  [ -f "$share/$f" ] || fail "not installed: share/granflow/$f"
done

version=$("$bin" --version) || fail "granflow --version failed"
echo "$version"
echo "$version" | grep -Eq '^granflow [0-9]+\.[0-9]+\.[0-9]+ \(git ([0-9a-f]{12}|unknown), (Trilinos|PETSc)\)$' \
  || fail "unexpected --version output '$version'"
hash=$(echo "$version" | sed -E 's/.*\(git ([^,]*), .*\)$/\1/')

# The installed granflow must call the installed scripts: mark the installed band plot.
echo 'open(os.path.join(sys.argv[-1], "installed_script_was_used"), "w").close()' \
  >> "$share/scripts/plot_band.py"

cd "$work" || exit 1
env -u GRANFLOW_SCRIPTS_DIR -u GRANFLOW_PLOTS "$bin" solve "$share/parameter_files/split_bottom_dry.prm" \
  --set "Mesh/Radial cells=24" --set "Mesh/Vertical cells=10" --set "Mesh/Split refinements=1" \
  --set "Output/Quiet=true" --set "Output/Directory=run" > solve.log 2>&1 \
  || { cat solve.log; fail "the installed granflow solve failed"; }
cat solve.log
grep -q '"converged": true' run/summary.json || fail "no converged summary.json"
grep -q "\"git_hash\": \"$hash\"" run/summary.json || fail "summary.json lacks git_hash $hash"
grep -q '"granflow_version": "' run/summary.json || fail "summary.json lacks granflow_version"
if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  [ -f run/band.png ] || fail "no band.png although matplotlib is present"
  [ -f run/installed_script_was_used ] || fail "band.png was not made by the installed script"
fi
echo "install test: ok"
