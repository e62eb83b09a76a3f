#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "semmap/mapping/offline_mapper.hpp"

namespace semmap::mapping {
namespace {

TEST(OfflineMapper, RejectsBadOptionsByName) {
  MappingOptions options;
  options.graph.loop_closure.min_overlap = 2.0;
  try {
    OfflineMapper mapper(options);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose_graph.loop_closure.min_overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semmap::mapping
