#pragma once
// The fuzz targets: each takes arbitrary bytes as one input of a reader (a file's content) or of a
// node (a serialized DDS sample), and must end in a result or the reader's documented error —
// never a crash, a hang, an unbounded allocation or another exception. libFuzzer drives them
// (libfuzzer_entry.cpp, clang), and corpus_test.cpp replays their corpora in the unit suite.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace semmap::fuzz {

using Target = void (*)(const std::uint8_t* data, std::size_t size);

struct NamedTarget {
  const char* name;  // also the corpus folder: tests/fuzz/corpus/<name>
  Target run;
};

// Every target, in a fixed order.
const std::vector<NamedTarget>& targets();

}  // namespace semmap::fuzz
