#pragma once
// The recorder's out_dir: one robot folder per robot id, and a manifest (.semmap-recording) that
// lists what this recorder wrote there. A second run never mixes with the first: it refuses a
// folder holding an earlier recording, or, when told to replace it, removes exactly the entries
// the manifest lists (nothing else in out_dir is touched). A folder it did not write is never
// written into. Robot ids name folders only after is_valid_robot_id (no '/', no '..').

#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

namespace semmap::recorder {

class RecordingFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RecordingFolder {
 public:
  static constexpr const char* kManifestName = ".semmap-recording";

  // Nothing on disk yet: see check() and claim(). run_id names the launcher run (empty: none); a
  // recorder restarted within the same run resumes its own recording instead of replacing it.
  RecordingFolder(std::string out_dir, bool replace_previous, std::string run_id = {});

  // Reads only: throws RecordingFolderError when out_dir holds an earlier recording and
  // replace_previous is false, or when out_dir exists and is not a folder. For configure().
  void check() const;
  // check(), then removes an earlier recording (replace_previous) and creates out_dir.
  void claim();

  // out_dir/<robot_id>, created and listed in the manifest on first use. Throws
  // RecordingFolderError for an invalid robot id, or a non-empty folder of that name that this
  // run did not create (an earlier run without a manifest, or a foreign folder).
  std::string robot_dir(const std::string& robot_id);
  // out_dir/<name> for a file directly in out_dir (status.csv), listed in the manifest.
  std::string top_level_file(const std::string& name);

  const std::string& out_dir() const { return out_dir_; }

 private:
  void add_to_manifest_locked(const std::string& entry);

  bool resumes_this_run() const;

  std::string out_dir_;
  bool replace_previous_;
  std::string run_id_;
  std::mutex mutex_;
  std::set<std::string> entries_;  // robot folders and files of this run
};

}  // namespace semmap::recorder
