#pragma once
// What every subcommand does with its outputs, in one place:
//  1. before any work, check_outputs() refuses an output that is, contains or lies inside one of
//     its inputs, and an output folder that cannot be created or written (std::invalid_argument:
//     exit code 2, naming both paths or the folder);
//  2. the files are written under a hidden staging folder and renamed into place at the end
//     (core/output_guard.hpp), so a failed run leaves no half-written file and never a mix.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "semmap/core/output_guard.hpp"

namespace semmap::tools {

struct Output {
  std::string name;     // the option, e.g. "--out"
  std::string path;     // empty: not given
  bool folder = false;  // a folder of outputs, or one file (written in its folder)
  // Files written beside a file output (e.g. the .geojson beside the pick-slot JSON), also
  // compared with the inputs.
  std::vector<std::string> siblings = {};
};

inline void check_outputs(const std::vector<NamedPath>& inputs, const std::vector<Output>& outputs) {
  std::vector<NamedPath> written;
  for (const Output& out : outputs) {
    if (out.path.empty()) continue;
    written.push_back({out.name, out.path});
    for (const std::string& s : out.siblings) written.push_back({out.name, s});
  }
  check_outputs_apart(inputs, written);
  for (const Output& out : outputs) {
    if (out.path.empty()) continue;
    if (!out.folder && std::filesystem::is_directory(out.path)) {
      throw std::invalid_argument(out.name + " " + out.path + ": is a folder (give a file name)");
    }
    const std::string folder = out.folder ? out.path : folder_of(out.path);
    if (const auto problem = folder_write_problem(folder)) throw std::invalid_argument(out.name + " " + *problem);
  }
}

// A file name that replaces the extension (for siblings).
inline std::string with_extension(const std::string& path, const std::string& ext) {
  return std::filesystem::path(path).replace_extension(ext).string();
}

// Writes one output file through a stage in its folder: `write(staged_path)` then rename.
template <class Write>
void write_output_file(const std::string& path, Write&& write) {
  OutputStage stage(folder_of(path));
  write(stage.path(std::filesystem::path(path).filename().string()));
  stage.commit();
}

}  // namespace semmap::tools
