// The libFuzzer binary (clang, -fsanitize=fuzzer): SEMMAP_FUZZ_TARGET in the environment names the
// target (scripts/fuzz.sh runs each over its corpus).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz_targets.hpp"

namespace {
semmap::fuzz::Target chosen_target() {
  const char* name = std::getenv("SEMMAP_FUZZ_TARGET");
  for (const auto& t : semmap::fuzz::targets()) {
    if (name != nullptr && std::strcmp(t.name, name) == 0) return t.run;
  }
  std::fprintf(stderr, "semmap_fuzz: set SEMMAP_FUZZ_TARGET to one of:");
  for (const auto& t : semmap::fuzz::targets()) std::fprintf(stderr, " %s", t.name);
  std::fprintf(stderr, "\n");
  std::exit(2);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const semmap::fuzz::Target run = chosen_target();
  run(data, size);
  return 0;
}
