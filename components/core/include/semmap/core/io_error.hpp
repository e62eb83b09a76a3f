#pragma once
// The one error type every reader throws: which file, which line (0 when not line-based), why.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace semmap {

class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::size_t line, std::string reason)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + reason),
        file_(std::move(file)),
        line_(line),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

}  // namespace semmap
