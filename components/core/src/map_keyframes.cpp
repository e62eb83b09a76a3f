#include "semmap/core/map_keyframes.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "semmap/core/io_error.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"

namespace semmap {

namespace fs = std::filesystem;

std::string keyframe_cloud_name(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu.pcd", i);
  return name;
}

void write_map_keyframes(const std::string& dir, const MapKeyframes& keyframes) {
  if (keyframes.poses_map.size() != keyframes.clouds.size()) {
    throw std::invalid_argument("map keyframes: " + std::to_string(keyframes.poses_map.size()) + " poses but " +
                                std::to_string(keyframes.clouds.size()) + " clouds");
  }
  const fs::path clouds_dir = fs::path(dir) / "keyframes";
  fs::create_directories(clouds_dir);
  for (std::size_t i = 0; i < keyframes.clouds.size(); ++i) {
    write_pcd((clouds_dir / keyframe_cloud_name(i)).string(), keyframes.clouds[i]);
  }
  // A previous, longer run in the same folder must not leave clouds that no pose names.
  for (std::size_t i = keyframes.clouds.size();; ++i) {
    const fs::path stale = clouds_dir / keyframe_cloud_name(i);
    if (!fs::exists(stale)) break;
    fs::remove(stale);
  }
  write_tum((fs::path(dir) / "keyframes.tum").string(), keyframes.poses_map);
}

MapKeyframes read_map_keyframes(const std::string& dir) {
  MapKeyframes keyframes;
  const std::string tum = (fs::path(dir) / "keyframes.tum").string();
  if (!fs::exists(tum)) throw ParseError(tum, 0, "missing (not the output folder of semmap map?)");
  keyframes.poses_map = read_tum(tum);
  const fs::path clouds_dir = fs::path(dir) / "keyframes";
  std::size_t on_disk = 0;
  if (fs::is_directory(clouds_dir)) {
    for (const auto& entry : fs::directory_iterator(clouds_dir)) on_disk += entry.path().extension() == ".pcd";
  }
  if (on_disk != keyframes.poses_map.size()) {
    throw ParseError(clouds_dir.string(), 0,
                     "holds " + std::to_string(on_disk) + " keyframe clouds but keyframes.tum has " +
                         std::to_string(keyframes.poses_map.size()) + " poses");
  }
  keyframes.clouds.reserve(on_disk);
  for (std::size_t i = 0; i < on_disk; ++i) {
    const fs::path path = clouds_dir / keyframe_cloud_name(i);
    if (!fs::exists(path)) throw ParseError(path.string(), 0, "missing (keyframe clouds are numbered from 000000)");
    keyframes.clouds.push_back(read_pcd(path.string()));
  }
  return keyframes;
}

}  // namespace semmap
