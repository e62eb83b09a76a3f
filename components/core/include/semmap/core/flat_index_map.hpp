#pragma once
// A hash map from 63-bit keys (packed voxel indices) to 32-bit slots: open addressing with linear
// probing in one flat array. Voxel filters and NDT grids look up every point of every scan; a
// node-based std::unordered_map spends most of that time allocating and chasing pointers.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace semmap {

class FlatIndexMap {
 public:
  // Keys must be < 2^63: the all-ones key marks an empty entry.
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

  explicit FlatIndexMap(std::size_t expected_keys = 0) { rehash(capacity_for(expected_keys)); }

  // The slot stored under key, inserting new_slot when the key is absent; .second is true on insert.
  std::pair<std::uint32_t, bool> try_emplace(std::uint64_t key, std::uint32_t new_slot) {
    if (key == kEmptyKey) throw std::invalid_argument("FlatIndexMap: the all-ones key is reserved");
    if ((size_ + 1) * 2 > entries_.size()) rehash(entries_.size() * 2);
    Entry& e = entries_[probe(key)];
    if (e.key == key) return {e.slot, false};
    e = {key, new_slot};
    ++size_;
    return {new_slot, true};
  }

  std::optional<std::uint32_t> find(std::uint64_t key) const {
    if (key == kEmptyKey) return std::nullopt;
    const Entry& e = entries_[probe(key)];
    return e.key == key ? std::optional<std::uint32_t>(e.slot) : std::nullopt;
  }

  // Replaces the slot of a key that is present (no-op otherwise).
  void assign(std::uint64_t key, std::uint32_t slot) {
    if (key == kEmptyKey) return;
    Entry& e = entries_[probe(key)];
    if (e.key == key) e.slot = slot;
  }

  std::size_t size() const { return size_; }

 private:
  struct Entry {
    std::uint64_t key = kEmptyKey;
    std::uint32_t slot = 0;
  };

  // At most half full: probes stay short.
  static std::size_t capacity_for(std::size_t keys) {
    std::size_t c = 16;
    while (c < 2 * keys) c *= 2;
    return c;
  }

  // The entry holding key, or the empty entry where it would go (the table is never full).
  std::size_t probe(std::uint64_t key) const {
    std::size_t i = home(key);
    while (entries_[i].key != key && entries_[i].key != kEmptyKey) i = (i + 1) & mask_;
    return i;
  }

  // Fibonacci hashing: neighbouring voxel keys spread over the table.
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }

  void rehash(std::size_t capacity) {
    std::vector<Entry> old = std::move(entries_);
    entries_.assign(capacity, Entry{});
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (const Entry& e : old)
      if (e.key != kEmptyKey) try_emplace(e.key, e.slot);
  }

  std::vector<Entry> entries_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  std::size_t size_ = 0;
};

}  // namespace semmap
