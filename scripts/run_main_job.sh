#!/usr/bin/env bash
# Fresh machine to first result: install dependencies, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
bash scripts/build.sh
./build/granflow solve parameter_files/split_bottom_dry.prm
