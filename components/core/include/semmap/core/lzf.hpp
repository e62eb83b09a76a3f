#pragma once
// LZF decompression (the codec of PCD's binary_compressed), bounds-checked on every access.

#include <cstddef>

namespace semmap {

// Returns the number of bytes written to out, or 0 when the input is corrupt or out is too small.
std::size_t lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size);

}  // namespace semmap
