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

// One TUM line ("timestamp tx ty tz qx qy qz qw") with the stamp printed exactly from its nanoseconds.
std::string tum_line(long long stamp_ns, double tx, double ty, double tz, double qx, double qy, double qz, double qw);

}  // namespace semmap::recorder
