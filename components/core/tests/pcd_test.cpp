#include "semmap/core/pcd.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

PointCloud sample_cloud(bool with_intensity) {
  PointCloud cloud;
  for (int i = 0; i < 50; ++i) {
    cloud.points.emplace_back(0.1f * i, -0.2f * i, 1.0f + i);
    if (with_intensity) cloud.intensity.push_back(static_cast<float>(i % 7));
  }
  cloud.sensor_origin = Eigen::Vector3d(1.5, -2.0, 0.75);
  return cloud;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("semmap_pcd_test_" + name)).string();
}

TEST(Pcd, BinaryRoundTripIsExact) {
  for (bool with_intensity : {false, true}) {
    const PointCloud cloud = sample_cloud(with_intensity);
    const std::string path = temp_path("roundtrip.pcd");
    write_pcd(path, cloud);
    const PointCloud back = read_pcd(path);
    ASSERT_EQ(back.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(back.points[i], cloud.points[i]);
    EXPECT_EQ(back.intensity, cloud.intensity);
    EXPECT_EQ(back.sensor_origin, cloud.sensor_origin);
    std::filesystem::remove(path);
  }
}

TEST(Pcd, ReadsAsciiWithExtraFieldsAndCounts) {
  const std::string text =
      "VERSION .7\nFIELDS x y z rgb normal intensity\nSIZE 4 4 4 4 4 4\nTYPE F F F U F F\nCOUNT 1 1 1 1 3 1\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
      "1 2 3 255 0 0 1 9\n4 5 6 0 1 0 0 8\n";
  const PointCloud cloud = parse_pcd(text, "a.pcd");
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(cloud.intensity, (std::vector<float>{9, 8}));
}

TEST(Pcd, RejectsMalformedHeadersWithFileAndLine) {
  auto error = [](const std::string& text) {
    try {
      parse_pcd(text, "bad.pcd");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  EXPECT_EQ(error(head + "DATA lzma\n"), "bad.pcd:7: unsupported DATA kind 'lzma' (ascii, binary, binary_compressed)");
  EXPECT_EQ(error("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n"),
            "bad.pcd: the fields x, y and z are required");
  EXPECT_EQ(error(head + "DATA ascii\n1 2 3\n"), "bad.pcd:8: truncated: 1 of 2 points");
  EXPECT_EQ(error(head + "DATA ascii\n1 2 3\n1 2\n"), "bad.pcd:9: expected 3 values, got 2");
  EXPECT_EQ(error(head + "DATA binary\n" + std::string(12, '\0')),
            "bad.pcd: truncated: header says 2 points of 12 bytes, the file holds 12 bytes of data");
  EXPECT_EQ(error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n"),
            "bad.pcd: POINTS (3) differs from WIDTH x HEIGHT (4)");
  EXPECT_EQ(error("garbage\n"), "bad.pcd:1: unknown header line 'garbage'");
  EXPECT_EQ(error(""), "bad.pcd: no DATA line: not a PCD file, or its header is truncated");
}

TEST(Pcd, TruncationAtEveryByteNeverCrashes) {
  const std::string path = temp_path("trunc.pcd");
  write_pcd(path, sample_cloud(true));
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t rejected = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      parse_pcd(bytes.substr(0, n), "t.pcd");
    } catch (const ParseError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, bytes.size());  // every strict prefix is incomplete
  std::filesystem::remove(path);
}

TEST(Pcd, CorpusOfMutatedFilesIsRejectedCleanly) {
  const std::string ascii =
      "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 4\n5 6 7 8\n9 10 11 12\n";
  EXPECT_GT(testing::expect_parse_or_reject(ascii, [](const std::string& t) { parse_pcd(t, "corpus.pcd"); }), 0u);
  const std::string path = temp_path("corpus.pcd");
  write_pcd(path, sample_cloud(true));
  const std::string binary = testing::read_bytes(path);
  EXPECT_GT(testing::expect_parse_or_reject(binary, [](const std::string& t) { parse_pcd(t, "corpus.pcd"); }), 0u);
  std::filesystem::remove(path);
}

TEST(Pcd, ReadsTheRealScans) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const PointCloud source = read_pcd(data + "/scans/velodyne_pair/source.pcd");
  const PointCloud target = read_pcd(data + "/scans/velodyne_pair/target.pcd");
  EXPECT_EQ(source.size(), 69792u);
  EXPECT_EQ(target.size(), 69088u);
  EXPECT_EQ(source.intensity.size(), source.size());
  // binary_compressed (LZF), as PCL's tutorial data ships it.
  const PointCloud room1 = read_pcd(data + "/scans/room_pair/room_scan1.pcd");
  const PointCloud room2 = read_pcd(data + "/scans/room_pair/room_scan2.pcd");
  EXPECT_EQ(room1.size(), 112586u);
  EXPECT_EQ(room2.size(), 112624u);
  // A room a few metres across: every finite point within 20 m of the sensor.
  std::size_t finite = 0;
  for (const auto& p : room1.points) {
    if (!p.allFinite()) continue;
    ++finite;
    ASSERT_LT(p.norm(), 20.0f);
  }
  EXPECT_GT(finite, 100000u);
}

}  // namespace
}  // namespace semmap
