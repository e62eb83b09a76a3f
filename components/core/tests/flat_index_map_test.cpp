#include "semmap/core/flat_index_map.hpp"

#include <cstdint>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include <gtest/gtest.h>

namespace semmap {
namespace {

TEST(FlatIndexMap, AgreesWithAStandardMapWhileItGrows) {
  FlatIndexMap map;  // starts small: the 5,000 keys force several rehashes
  std::unordered_map<std::uint64_t, std::uint32_t> reference;
  std::mt19937_64 rng(7);
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const std::uint64_t key = rng() % 5000 * 0x10000001ull;  // repeats, and keys sharing low bits
    const auto [slot, inserted] = map.try_emplace(key, i);
    const auto [it, reference_inserted] = reference.try_emplace(key, i);
    ASSERT_EQ(inserted, reference_inserted) << "key " << key;
    ASSERT_EQ(slot, it->second) << "key " << key;
  }
  EXPECT_EQ(map.size(), reference.size());
  for (const auto& [key, slot] : reference) EXPECT_EQ(map.find(key), slot);
  EXPECT_EQ(map.find(5001 * 0x10000001ull), std::nullopt);
}

TEST(FlatIndexMap, AssignChangesOnlyAKeyThatIsPresent) {
  FlatIndexMap map(4);
  map.try_emplace(3, 30);
  map.assign(3, 31);
  map.assign(4, 40);
  EXPECT_EQ(map.find(3), 31u);
  EXPECT_EQ(map.find(4), std::nullopt);
  EXPECT_EQ(map.size(), 1u);
}

TEST(FlatIndexMap, RefusesTheReservedKey) {
  FlatIndexMap map;
  EXPECT_THROW(map.try_emplace(FlatIndexMap::kEmptyKey, 0), std::invalid_argument);
  EXPECT_EQ(map.find(FlatIndexMap::kEmptyKey), std::nullopt);
}

}  // namespace
}  // namespace semmap
