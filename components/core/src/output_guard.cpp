#include "semmap/core/output_guard.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace semmap {
namespace {

namespace fs = std::filesystem;

fs::path canonical_form(const std::string& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = fs::path(path);
  fs::path result = fs::weakly_canonical(absolute, ec);
  if (ec) result = absolute.lexically_normal();
  // "dir/" and "dir" are one folder.
  if (!result.has_filename() && result.has_parent_path() && result != result.root_path()) result = result.parent_path();
  return result;
}

// True when `inner` lies strictly inside `outer`.
bool lies_inside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return i != inner.end();
}

std::string named(const NamedPath& p) { return p.name + " " + p.path; }

}  // namespace

void check_outputs_apart(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    const fs::path o = canonical_form(out.path);
    for (const NamedPath& in : inputs) {
      if (in.path.empty()) continue;
      const fs::path i = canonical_form(in.path);
      if (o == i) {
        throw std::invalid_argument(named(out) + " is the input " + named(in) +
                                    ": refusing to overwrite an input (choose another " + out.name + ")");
      }
      if (lies_inside(i, o)) {
        throw std::invalid_argument(named(out) + " contains the input " + named(in) +
                                    ": refusing to write over or beside an input (choose a folder outside it)");
      }
      if (lies_inside(o, i)) {
        throw std::invalid_argument(named(out) + " lies inside the input " + named(in) +
                                    ": refusing to write into an input (choose a folder outside it)");
      }
    }
  }
}

std::optional<std::string> folder_write_problem(const std::string& dir) {
  if (dir.empty()) return std::string("the output folder is an empty path");
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (ec) return dir + ": " + ec.message();
  p = p.lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  fs::path existing = p;
  while (true) {
    const fs::file_status status = fs::status(existing, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
      return dir + ": cannot check the output folder: " + existing.string() + ": " + ec.message();
    }
    if (fs::exists(status)) break;
    if (!existing.has_parent_path() || existing.parent_path() == existing) {
      return dir + ": cannot be created (no existing folder above it)";
    }
    existing = existing.parent_path();
  }
  const bool is_target = existing == p;
  const std::string prefix = is_target ? dir + ": the output folder " : dir + ": cannot be created: " + existing.string() + " ";
  if (!fs::is_directory(existing, ec)) return prefix + "exists and is not a folder";
  if (::access(existing.c_str(), W_OK | X_OK) != 0) return prefix + "is not writable (" + std::strerror(errno) + ")";
  return std::nullopt;
}

std::string folder_of(const std::string& file) {
  const fs::path parent = fs::path(file).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

OutputStage::OutputStage(std::string folder) : folder_(std::move(folder)) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) throw std::runtime_error(folder_ + ": cannot create the output folder: " + ec.message());
  staging_ = (fs::path(folder_) / (".semmap-partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++))).string();
  fs::create_directory(staging_, ec);
  if (ec) throw std::runtime_error(folder_ + ": cannot write in the output folder: " + ec.message());
}

OutputStage::~OutputStage() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string OutputStage::path(const std::string& relative) const {
  const fs::path p = fs::path(staging_) / relative;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error(p.parent_path().string() + ": cannot create a folder: " + ec.message());
  return p.string();
}

void OutputStage::commit() {
  if (committed_) return;
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(staging_)) {
    if (!entry.is_directory()) files.push_back(entry.path());
  }
  for (const fs::path& staged : files) {
    const fs::path target = fs::path(folder_) / fs::relative(staged, staging_);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw std::runtime_error(target.parent_path().string() + ": cannot create a folder: " + ec.message());
    fs::rename(staged, target, ec);
    if (ec) throw std::runtime_error(target.string() + ": cannot move the new file into place: " + ec.message());
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

}  // namespace semmap
