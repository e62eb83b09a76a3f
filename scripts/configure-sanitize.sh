#!/usr/bin/env bash
# Configures build-sanitize/: clang with AddressSanitizer + UBSan and libFuzzer's coverage
# instrumentation, the libraries and unit tests only. One build serves both the sanitizer run of
# the unit suite (scripts/test.sh --sanitize) and the fuzzer (scripts/fuzz.sh, target semmap_fuzz):
# CI compiled the libraries twice before, once per tool.
# -O2 -g1: clang at -O1 inlines too little for Eigen's templates, and the registration-heavy
# unit tests ran 1.7x slower than at -O2 (SessionAligner.ARestartedSession...: 57 s against 33 s);
# build plus unit tests came out about even (docs/performance.md, "Build and CI"). -g1 keeps the
# line tables, so reports show function, file and line.
# NDEBUG as in the other builds (with asserts on, the suite took as long; nothing more was found).
set -euo pipefail
cd "$(dirname "$0")/.."
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
# A build-sanitize/ configured by GCC (before this script) cannot switch compiler in place.
if [ -f build-sanitize/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' build-sanitize/CMakeCache.txt; then
  echo "configure-sanitize: build-sanitize/ was configured with another compiler; reconfiguring it with clang"
  rm -rf build-sanitize
fi
flags="-O2 -g1 -DNDEBUG -fsanitize=fuzzer-no-link -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSEMMAP_SANITIZE=ON -DSEMMAP_FUZZ=ON -DSEMMAP_UNIT_TESTS_ONLY=ON -DSEMMAP_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" \
  -DSEMMAP_WERROR="$werror" >/dev/null
