#!/usr/bin/env bash
# Builds the libFuzzer binary semmap_fuzz in the sanitizer build (scripts/configure-sanitize.sh:
# clang, AddressSanitizer + UBSan) and runs every fuzz target over its corpus
# (tests/fuzz/corpus/<target>) for a while.
#   scripts/fuzz.sh                     every target, 3 s each (CI runs --seconds 1)
#   scripts/fuzz.sh --seconds 600       longer: the documented long run (docs/security.md)
#   scripts/fuzz.sh --seconds 60 pcd    one target
# New inputs that reach new code go to build-sanitize/fuzz/corpus/<target> (not committed); a
# crash leaves build-sanitize/fuzz/crashes/<target>/crash-*, and the run fails. A crash, once
# fixed, is copied into tests/fuzz/corpus/<target>/ so that fuzz_corpus_tests replays it in the
# unit suite.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=3
if [ "${1:-}" = "--seconds" ]; then seconds=$2; shift 2; fi
scripts/setup.sh

scripts/configure-sanitize.sh
cmake --build build-sanitize --target semmap_fuzz -j "$(nproc)"
out=build-sanitize/fuzz  # corpus/, crashes/ and one log per target

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(ls tests/fuzz/corpus)
fi
# malloc_limit_mb: one allocation beyond it is reported where it happens (the crash file written
# at once), not after the RSS grew; symbolize=0 and detect_leaks=0 keep a report from stalling for
# minutes (leak checking and symbolizing a GiB heap under ptrace; seen on map_yaml). LeakSanitizer
# runs on the corpus in the unit suite (fuzz_corpus_tests in the sanitizer build).
export ASAN_OPTIONS=detect_leaks=0:new_delete_type_mismatch=0:allocator_may_return_null=0:symbolize=0
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${targets[@]}"; do
  mkdir -p "$out/corpus/$t" "$out/crashes/$t"
  # -rss_limit_mb: an input that makes a reader allocate more than this is a finding, as is one
  # slower than -timeout seconds. -max_len: a few KiB reach every header and count field.
  if SEMMAP_FUZZ_TARGET=$t timeout -s KILL $((seconds + 120)) build-sanitize/bin/semmap_fuzz "$out/corpus/$t" "tests/fuzz/corpus/$t" \
      -max_total_time="$seconds" -rss_limit_mb=1024 -malloc_limit_mb=512 -timeout=10 -max_len=4096 \
      -artifact_prefix="$out/crashes/$t/" -print_final_stats=1 >"$out/$t.log" 2>&1; then
    echo "fuzz $t: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$') runs in ${seconds} s, no crash"
  else
    echo "fuzz $t: FAILED, see $out/$t.log and $out/crashes/$t/" >&2
    tail -30 "$out/$t.log" >&2
    status=1
  fi
done
exit $status
