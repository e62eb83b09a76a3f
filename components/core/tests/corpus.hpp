#pragma once
// Corpus tests for parsers: every truncation of a valid input, and seeded mutations of it (bytes
// flipped, lines dropped or repeated, numbers replaced by garbage, huge counts), must either parse
// or throw semmap::ParseError. Anything else (another exception, a crash, a sanitizer report in
// the sanitizer build) fails the test.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "semmap/core/io_error.hpp"

namespace semmap::testing {

// Mutations of `valid`, reproducible for a seed.
inline std::vector<std::string> mutations_of(const std::string& valid, std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::vector<std::string> out;
  const std::vector<std::string> junk = {"nan", "-1", "1e309", "99999999999999999999", "", " ", "#", "\n", "x",
                                         "4294967296", "-0", "inf", "0x10", "\xff\xfe", "1,2", "\t"};
  for (int k = 0; k < count; ++k) {
    std::string s = valid;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 6) {
        case 0:  // flip a byte
          s[at] = static_cast<char>(rng() % 256);
          break;
        case 1: {  // drop a line
          const std::size_t begin = s.rfind('\n', at);
          const std::size_t end = s.find('\n', at);
          s.erase(begin == std::string::npos ? 0 : begin, end == std::string::npos ? std::string::npos : end - begin);
          break;
        }
        case 2: {  // repeat a line
          const std::size_t begin = s.rfind('\n', at);
          const std::size_t end = s.find('\n', at);
          const std::size_t b = begin == std::string::npos ? 0 : begin;
          s.insert(b, s.substr(b, (end == std::string::npos ? s.size() : end) - b));
          break;
        }
        case 3: {  // replace a token with junk
          std::size_t end = at;
          while (end < s.size() && s[end] != ' ' && s[end] != ',' && s[end] != '\n') ++end;
          s.replace(at, end - at, junk[rng() % junk.size()]);
          break;
        }
        case 4:  // insert junk
          s.insert(at, junk[rng() % junk.size()]);
          break;
        case 5:  // cut here
          s.resize(at);
          break;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Runs `parse` on every truncation (at most `max_truncations`, evenly spread) and `mutations`
// mutations of `valid`; returns how many inputs were rejected with a ParseError.
inline std::size_t expect_parse_or_reject(const std::string& valid, const std::function<void(const std::string&)>& parse,
                                          int mutations = 500, std::size_t max_truncations = 2000) {
  std::vector<std::string> inputs;
  const std::size_t step = std::max<std::size_t>(1, valid.size() / max_truncations);
  for (std::size_t n = 0; n < valid.size(); n += step) inputs.push_back(valid.substr(0, n));
  for (auto& m : mutations_of(valid, 12345u, mutations)) inputs.push_back(std::move(m));
  std::size_t rejected = 0;
  for (const std::string& input : inputs) {
    try {
      parse(input);
    } catch (const ParseError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ParseError: " << e.what() << "\ninput (" << input.size() << " bytes): " << input.substr(0, 300);
    }
  }
  return rejected;
}

inline std::string read_bytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::string bytes;
  if (f == nullptr) return bytes;
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), f)) > 0;) bytes.append(buffer, n);
  std::fclose(f);
  return bytes;
}

// The folder of real data beside the project (../shared/data), or "" when it is absent.
inline std::string shared_data_dir() {
  const std::string dir = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data";
  std::FILE* f = std::fopen((dir + "/README.md").c_str(), "r");
  if (f == nullptr) return "";
  std::fclose(f);
  return dir;
}

#define SEMMAP_REQUIRE_SHARED_DATA(dir)                                                            \
  const std::string dir = ::semmap::testing::shared_data_dir();                                   \
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent: this test reads real recorded data " \
                                   "that is not part of the repository"

}  // namespace semmap::testing
