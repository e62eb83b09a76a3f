#pragma once
// The regular files of one folder with given extensions, sorted by name: how the tools and sources
// that take "a folder of scans" (player, mapping, semmap places) list it.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace semmap {

// extensions with the dot (".pcd"); not recursive. Throws std::filesystem::filesystem_error when
// the folder cannot be read.
inline std::vector<std::string> files_with_extensions(const std::string& directory, const std::vector<std::string>& extensions) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace semmap
