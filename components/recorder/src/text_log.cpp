#include "semmap/recorder/text_log.hpp"

#include <filesystem>
#include <stdexcept>

namespace semmap::recorder {

TextLog::TextLog(const std::string& path, const std::string& header_line) : path_(path) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) throw std::runtime_error(path + ": cannot create its directory: " + ec.message());
  out_.open(path);
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << header_line << '\n' << std::flush;
}

void TextLog::append(const std::string& line) {
  out_ << line << '\n' << std::flush;
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace semmap::recorder
