#pragma once
// An append-only text file (CSV or TUM) flushed per line, so it can be followed while recording.

#include <fstream>
#include <string>

namespace semmap::recorder {

class TextLog {
 public:
  // Creates the parent directory; throws std::runtime_error naming the file when it cannot be opened.
  TextLog(const std::string& path, const std::string& header_line);
  void append(const std::string& line);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace semmap::recorder
