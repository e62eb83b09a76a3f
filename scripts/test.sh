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
  # -O1 -g1 instead of RelWithDebInfo's -O2 -g: with the sanitizers' instrumentation, full debug
  # info (variable locations) and -O2 made the Eigen-heavy files compile 2-3x slower (g2o.cpp:
  # 94 s -> 41 s of CPU). -O1 is what the ASan documentation recommends; -g1 keeps the line
  # tables, so sanitizer reports still show function, file and line. NDEBUG stays as before.
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEMMAP_SANITIZE=ON \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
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
