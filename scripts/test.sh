#!/usr/bin/env bash
# Installs what is missing, builds and runs the whole test suite through ctest.
#   scripts/test.sh              Release build in build/, every test (unit and system)
#   scripts/test.sh --sanitize   unit tests built by clang with AddressSanitizer + UBSan in build-sanitize/
#                                (scripts/configure-sanitize.sh; the same build gives scripts/fuzz.sh its binary)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

jobs=$(nproc)
if [ "${1:-}" = "--sanitize" ]; then
  scripts/configure-sanitize.sh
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
