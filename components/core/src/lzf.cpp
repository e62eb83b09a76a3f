#include "semmap/core/lzf.hpp"

namespace semmap {

std::size_t lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    unsigned ctrl = in[ip++];
    if (ctrl < (1u << 5)) {  // a literal run of ctrl + 1 bytes
      const std::size_t run = ctrl + 1;
      if (ip + run > in_size || op + run > out_size) return 0;
      for (std::size_t k = 0; k < run; ++k) out[op++] = in[ip++];
    } else {  // a back reference
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return 0;
        len += in[ip++];
      }
      if (ip >= in_size) return 0;
      const std::size_t distance = ((ctrl & 0x1fu) << 8) + in[ip++] + 1;
      len += 2;
      if (distance > op || op + len > out_size) return 0;
      std::size_t ref = op - distance;
      for (std::size_t k = 0; k < len; ++k) out[op++] = out[ref++];
    }
  }
  return op;
}

}  // namespace semmap
