#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite through ctest.
#   scripts/test.sh              Release build in build/, every test (unit and system)
#   scripts/test.sh --sanitize   unit tests built with AddressSanitizer + UBSan in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

jobs=$(nproc)
if [ "${1:-}" = "--sanitize" ]; then
  werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEMMAP_SANITIZE=ON \
        -DSEMMAP_UNIT_TESTS_ONLY=ON -DSEMMAP_BUILD_BENCH=OFF -DSEMMAP_WERROR="$werror"
  cmake --build build-sanitize -j "$jobs"
  # new_delete_type_mismatch: Fast DDS 2.9 deletes its StatisticsWriterImpl through a base pointer of
  # another size (inside libfastrtps, not semmap code); every other ASan check stays on.
  export ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0
  export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-sanitize -L unit --output-on-failure -j "$jobs"
  exit 0
fi

scripts/build.sh
status=0
ctest --test-dir build --output-on-failure -j "$jobs" || status=$?
# A SIGKILLed process (the restart test does that on purpose) leaves shared-memory segments behind.
fastdds shm clean >/dev/null 2>&1 || true
exit $status
