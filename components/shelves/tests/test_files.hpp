#pragma once
// A small text file in the test's temporary directory, for the readers that take a path.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace semmap::shelves {

inline std::string write_test_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace semmap::shelves
