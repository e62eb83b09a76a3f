// Every fuzz target over its corpus (tests/fuzz/corpus/<target>/): the red-team's inputs as seeds,
// and every input a fuzzing run found crashing, kept as a regression test once fixed.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "fuzz_targets.hpp"

namespace semmap::fuzz {
namespace {

namespace fs = std::filesystem;

class FuzzCorpus : public ::testing::TestWithParam<NamedTarget> {};

TEST_P(FuzzCorpus, EveryInputEndsInAResultOrTheDocumentedError) {
  const fs::path dir = fs::path(SEMMAP_SOURCE_DIR) / "tests/fuzz/corpus" / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir << ": every target keeps at least one seed";
  std::size_t inputs = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    GetParam().run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  }
  EXPECT_GT(inputs, 0u);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<NamedTarget>& target) { return std::string(target.param.name); });

}  // namespace
}  // namespace semmap::fuzz
