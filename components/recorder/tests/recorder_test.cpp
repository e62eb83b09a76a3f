#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "semmap/core/pcd.hpp"
#include "semmap/recorder/cloud_log.hpp"
#include "semmap/recorder/recorder_options.hpp"

namespace semmap::recorder {
namespace {

namespace fs = std::filesystem;

TEST(CloudLog, WritesPcdsAndAnIndexWithChecksums) {
  const fs::path dir = fs::temp_directory_path() / "semmap_cloud_log_test";
  fs::remove_all(dir);
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  cloud.seq = 7;
  cloud.stamp_ns = 99;
  {
    CloudLog log(dir.string(), true);
    log.add(cloud);
    log.flush();
  }
  EXPECT_EQ(read_pcd((dir / "000000.pcd").string()).points, cloud.points);
  std::ifstream index((dir / "index.csv").string());
  std::string header, row;
  std::getline(index, header);
  std::getline(index, row);
  EXPECT_EQ(header, "seq,stamp_ns,points,crc32_xyz");
  EXPECT_EQ(row, "7,99,2," + std::to_string(xyz_crc32(cloud)));
  fs::remove_all(dir);
}

TEST(RecorderOptions, NeedsATopicAndAnOutputDirectory) {
  auto error = [](const std::string& yaml) {
    try {
      read_recorder_options(config::Node::from_string(yaml, "r.yaml"));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("topics: [{topic: semmap/scans}]\n"), "r.yaml:1: out_dir: missing required key (a string)");
  EXPECT_EQ(error("out_dir: x\ntopics: []\n"), "r.yaml:2: topics: name at least one topic to record");
  EXPECT_EQ(error("out_dir: x\ntopics: [{topic: semmap/scans, qos: fast}]\n"),
            "r.yaml:2: topics: qos of semmap/scans must be stream, lossless or map (got fast)");
}

}  // namespace
}  // namespace semmap::recorder
