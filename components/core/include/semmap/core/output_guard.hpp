#pragma once
// Writing outputs without destroying inputs:
//  - check_outputs_apart refuses an output that is, contains or lies inside an input (paths
//    compared after std::filesystem::weakly_canonical, so "a/../b", symlinks and "./" all count);
//  - folder_write_problem tells, before any work, whether a folder can be created and written
//    (nothing is created);
//  - OutputStage writes files under a hidden staging folder beside their final place and renames
//    them into place on commit(), so a failed or interrupted run never leaves a half-written file
//    where a good one was.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace semmap {

// A path with the name the user knows it by ("--out", "cloud", "--scans"), for messages.
struct NamedPath {
  std::string name;
  std::string path;
};

// Throws std::invalid_argument naming both when an output is an input, contains one (an output
// folder around an input file), or lies inside one (an output inside an input folder). Empty
// paths are ignored.
void check_outputs_apart(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

// Why `dir` cannot be used as an output folder: it, or the nearest existing folder it would be
// created in, is not a folder or not writable. nullopt when it can. Creates nothing.
std::optional<std::string> folder_write_problem(const std::string& dir);

// The folder an output file goes to ("." for a bare file name).
std::string folder_of(const std::string& file);

class OutputStage {
 public:
  // Creates `folder` (and its parents) and a hidden staging folder inside it. Throws
  // std::runtime_error naming the folder when it cannot.
  explicit OutputStage(std::string folder);
  // Removes the staging folder with whatever is left in it (nothing after commit()).
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  // Where to write what will be folder/relative once committed (sub-folders are created).
  std::string path(const std::string& relative) const;
  const std::string& staging_dir() const { return staging_; }
  const std::string& folder() const { return folder_; }
  // Renames every staged file into place (each rename atomic; sub-folders merged into existing
  // ones). Throws std::runtime_error naming the file when a rename fails.
  void commit();

 private:
  std::string folder_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace semmap
