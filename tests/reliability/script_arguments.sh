# Sourced by the reliability scripts called as `script GRANFLOW PRM WORK_DIR [--set ENTRY=VALUE
# ...]`: sets bin, prm and work, leaves the --set options in "$@" and empties WORK_DIR.
bin=$1
prm=$2
work=$3
shift 3
rm -rf "$work" && mkdir -p "$work" || exit 1
