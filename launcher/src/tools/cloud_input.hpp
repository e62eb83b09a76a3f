#pragma once
// The point-cloud files the tools take: .pcd or .ply, chosen by extension.
#include <filesystem>
#include <string>

#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap::tools {

// False for any other extension; the readers throw ParseError naming the file for bad content.
inline bool read_cloud(const std::string& path, PointCloud& cloud) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd") {
    cloud = read_pcd(path);
    return true;
  }
  if (ext == ".ply") {
    cloud = read_ply(path);
    return true;
  }
  return false;
}

}  // namespace semmap::tools
