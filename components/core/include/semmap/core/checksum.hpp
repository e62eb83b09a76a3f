#pragma once
// CRC-32 (IEEE 802.3, as zlib computes it), to check that data arrived unaltered.

#include <cstddef>
#include <cstdint>

namespace semmap {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace semmap
