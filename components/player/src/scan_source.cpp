#include "semmap/player/scan_source.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "semmap/core/file_listing.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::player {
namespace {

class FileSource : public ScanSource {
 public:
  FileSource(std::vector<std::string> files, bool kitti, std::optional<Trajectory> ground_truth)
      : files_(std::move(files)), kitti_(kitti), ground_truth_(std::move(ground_truth)) {}
  std::size_t size() const override { return files_.size(); }
  PointCloud load(std::size_t index) const override {
    return kitti_ ? read_kitti_bin(files_.at(index)) : read_pcd(files_.at(index));
  }
  std::string name(std::size_t index) const override { return files_.at(index); }
  std::optional<Trajectory> ground_truth() const override { return ground_truth_; }

 private:
  std::vector<std::string> files_;
  bool kitti_;
  std::optional<Trajectory> ground_truth_;
};

class SyntheticSource : public ScanSource {
 public:
  explicit SyntheticSource(SyntheticSequence sequence) : sequence_(std::move(sequence)) {}
  std::size_t size() const override { return sequence_.scans.size(); }
  PointCloud load(std::size_t index) const override { return sequence_.scans.at(index); }
  std::string name(std::size_t index) const override { return "synthetic #" + std::to_string(index); }
  std::optional<Trajectory> ground_truth() const override { return sequence_.T_map_sensor; }

 private:
  SyntheticSequence sequence_;
};

std::vector<std::string> list_files(const std::string& directory, const std::string& extension) {
  return files_with_extensions(directory, {extension});
}

}  // namespace

std::unique_ptr<ScanSource> open_scan_source(const PlayerOptions& options) {
  if (options.source == ScanSourceKind::kSynthetic) {
    return std::make_unique<SyntheticSource>(make_synthetic_sequence(options.synthetic));
  }
  const bool kitti = options.source == ScanSourceKind::kKittiDirectory;
  const std::string extension = kitti ? ".bin" : ".pcd";
  std::vector<std::string> files = list_files(options.path, extension);
  if (files.empty()) throw std::runtime_error(options.path + ": no " + extension + " files in this directory");
  std::optional<Trajectory> ground_truth;
  if (!options.ground_truth_tum.empty()) {
    ground_truth = read_tum(options.ground_truth_tum);
    if (ground_truth->size() != files.size()) {
      throw ParseError(options.ground_truth_tum, 0, "has " + std::to_string(ground_truth->size()) + " poses but " +
                                                        options.path + " has " + std::to_string(files.size()) +
                                                        " scans (one pose per scan expected)");
    }
  }
  return std::make_unique<FileSource>(std::move(files), kitti, std::move(ground_truth));
}

}  // namespace semmap::player
