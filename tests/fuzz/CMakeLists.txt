# Fuzz targets for every file reader and every IDL type through the sample checks
# (docs/security.md). The targets live in one library: the unit suite replays their corpora
# (fuzz_corpus_tests, any compiler), and with SEMMAP_FUZZ (clang) one libFuzzer binary runs them.
add_library(semmap_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(semmap_fuzz_targets PUBLIC semmap::core semmap::runtime semmap::flow)
semmap_target_defaults(semmap_fuzz_targets)

semmap_add_test(fuzz_corpus_tests SOURCES corpus_test.cpp LIBS semmap_fuzz_targets)

if(SEMMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SEMMAP_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/configure-sanitize.sh does)")
  endif()
  add_executable(semmap_fuzz libfuzzer_entry.cpp)
  target_link_libraries(semmap_fuzz PRIVATE semmap_fuzz_targets)
  semmap_target_defaults(semmap_fuzz)
  target_link_options(semmap_fuzz PRIVATE -fsanitize=fuzzer)
endif()
