#!/usr/bin/env bash
# The main job: installs what is missing, builds (Release) and runs semmap-launch config/demo.yaml.
# Outputs go to output/demo/. Extra arguments are passed to semmap-launch.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
exec build/bin/semmap-launch config/demo.yaml "$@"
