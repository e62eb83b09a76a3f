#!/usr/bin/env bash
# Configures and builds semmap (Release) into build/. Under CI (CI=true) warnings are errors.
#   scripts/build.sh [extra cmake -D options...]
set -euo pipefail
cd "$(dirname "$0")/.."
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSEMMAP_WERROR="$werror" "$@"
cmake --build build -j "$(nproc)"
