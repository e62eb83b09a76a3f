#include "semmap/recorder/recording_folder.hpp"

#include <filesystem>
#include <fstream>

#include "semmap/core/robot_id.hpp"

namespace semmap::recorder {
namespace fs = std::filesystem;

namespace {

// The entries an earlier run listed; only names that could have been written (robot ids, plain
// file names) are taken, so an edited manifest cannot point outside out_dir.
std::set<std::string> read_manifest(const fs::path& manifest) {
  std::set<std::string> entries;
  std::ifstream in(manifest);
  for (std::string line; std::getline(in, line);) {
    if (is_valid_robot_id(line) || line == "status.csv") entries.insert(line);
  }
  return entries;
}

constexpr const char* kRunPrefix = "run ";

// The run id the manifest's first line names ("" when none).
std::string manifest_run_id(const fs::path& manifest) {
  std::ifstream in(manifest);
  std::string first;
  std::getline(in, first);
  return first.rfind(kRunPrefix, 0) == 0 ? first.substr(4) : std::string();
}

}  // namespace

RecordingFolder::RecordingFolder(std::string out_dir, bool replace_previous, std::string run_id)
    : out_dir_(std::move(out_dir)), replace_previous_(replace_previous), run_id_(std::move(run_id)) {}

bool RecordingFolder::resumes_this_run() const {
  const fs::path manifest = fs::path(out_dir_) / kManifestName;
  return !run_id_.empty() && fs::exists(manifest) && manifest_run_id(manifest) == run_id_;
}

void RecordingFolder::check() const {
  std::error_code ec;
  const fs::file_status status = fs::status(out_dir_, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) throw RecordingFolderError(out_dir_ + ": exists and is not a folder");
  if (fs::exists(fs::path(out_dir_) / kManifestName) && !replace_previous_ && !resumes_this_run()) {
    throw RecordingFolderError(out_dir_ + " holds an earlier recording (" + kManifestName +
                               "): choose another out_dir, or set replace_previous: true to replace it");
  }
}

void RecordingFolder::claim() {
  check();
  const fs::path manifest = fs::path(out_dir_) / kManifestName;
  if (resumes_this_run()) {
    // Restarted within the same launcher run: the folders it listed are its own to append to.
    std::lock_guard<std::mutex> lock(mutex_);
    entries_ = read_manifest(manifest);
    return;
  }
  if (fs::exists(manifest)) {
    for (const std::string& entry : read_manifest(manifest)) fs::remove_all(fs::path(out_dir_) / entry);
    fs::remove(manifest);
  }
  fs::create_directories(out_dir_);
  // Present from the start, so that a killed run is known to the next one too.
  std::ofstream out(manifest.string(), std::ios::trunc);
  out << kRunPrefix << run_id_ << '\n';
  if (!out) throw RecordingFolderError(manifest.string() + ": cannot be written");
}

std::string RecordingFolder::robot_dir(const std::string& robot_id) {
  if (auto problem = robot_id_problem(robot_id)) throw RecordingFolderError("not recorded: " + *problem);
  std::lock_guard<std::mutex> lock(mutex_);
  const fs::path dir = fs::path(out_dir_) / robot_id;
  if (!entries_.count(robot_id)) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
      throw RecordingFolderError(dir.string() + " exists and was not written by this recording: robot '" + robot_id +
                                 "' is not recorded (remove the folder or choose another out_dir)");
    }
    fs::create_directories(dir);
    add_to_manifest_locked(robot_id);
  }
  return dir.string();
}

std::string RecordingFolder::top_level_file(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!entries_.count(name)) add_to_manifest_locked(name);
  return (fs::path(out_dir_) / name).string();
}

void RecordingFolder::add_to_manifest_locked(const std::string& entry) {
  entries_.insert(entry);
  std::ofstream manifest((fs::path(out_dir_) / kManifestName).string(), std::ios::app);
  manifest << entry << '\n';
  if (!manifest) throw RecordingFolderError(out_dir_ + "/" + kManifestName + ": cannot be written");
}

}  // namespace semmap::recorder
