#include "semmap/core/checksum.hpp"

#include <string>

#include <gtest/gtest.h>

namespace semmap {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(text.data(), text.size()), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32(nullptr, 0), 0u);
  // Incremental use gives the same result as one pass.
  EXPECT_EQ(crc32(text.data() + 4, 5, crc32(text.data(), 4)), 0xCBF43926u);
}

}  // namespace
}  // namespace semmap
