#include "semmap/core/ply.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("semmap_ply_test_" + name)).string();
}

std::string error_of(const std::string& text) {
  try {
    parse_ply(text, "bad.ply");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Ply, BinaryRoundTripIsExact) {
  PointCloud cloud;
  for (int i = 0; i < 40; ++i) {
    cloud.points.emplace_back(0.5f * i, -0.25f * i, 3.0f);
    cloud.intensity.push_back(static_cast<float>(i));
  }
  const std::string path = temp_path("roundtrip.ply");
  write_ply(path, cloud);
  const PointCloud back = read_ply(path);
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_EQ(back.intensity, cloud.intensity);
  std::filesystem::remove(path);
}

TEST(Ply, ReadsAsciiAndSkipsOtherPropertiesAndElements) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nproperty float scalar_intensity\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n1 2 3 255 0.5\n4 5 6 0 0.25\n3 0 1 1\n";
  const PointCloud cloud = parse_ply(text, "a.ply");
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(cloud.intensity, (std::vector<float>{0.5f, 0.25f}));
}

TEST(Ply, ReadsBigEndianAndAnElementBeforeTheVertices) {
  std::string text =
      "ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty list uchar float k\nelement vertex 1\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  auto put_be = [&](float v) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    for (int i = 3; i >= 0; --i) text.push_back(static_cast<char>(b[i]));
  };
  text.push_back(2);  // the camera's list of two floats, skipped
  put_be(9.0f);
  put_be(8.0f);
  put_be(1.5f);
  put_be(-2.0f);
  put_be(0.125f);
  const PointCloud cloud = parse_ply(text, "be.ply");
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3f(1.5f, -2.0f, 0.125f));
}

TEST(Ply, RejectsMalformedFilesWithFileAndLine) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n";
  EXPECT_EQ(error_of("PLY\n"), "bad.ply:1: not a PLY file (the first line must be 'ply')");
  EXPECT_EQ(error_of("ply\nformat binary 1.0\n"), "bad.ply:2: unknown format 'binary'");
  EXPECT_EQ(error_of(head + "property half z\nend_header\n"), "bad.ply:6: unknown property type 'half'");
  EXPECT_EQ(error_of(head + "end_header\n"), "bad.ply: the vertex element has no x, y and z properties");
  EXPECT_EQ(error_of(head + "property float z\n"), "bad.ply:6: no end_header line: the header is truncated");
  EXPECT_EQ(error_of(head + "property float z\nend_header\n" + std::string(20, '\0')),
            "bad.ply: truncated: 3 vertices of 12 bytes, the file holds 20 bytes of data");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n1 2\n"),
            "bad.ply:8: too few values for element vertex");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex -1\n"),
            "bad.ply:3: element count is not a non-negative integer: '-1'");
}

TEST(Ply, CorpusOfTruncatedAndMutatedFilesIsRejectedCleanly) {
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float intensity\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "1 2 3 4\n5 6 7 8\n9 10 11 12\n3 0 1 2\n";
  EXPECT_GT(testing::expect_parse_or_reject(ascii, [](const std::string& t) { parse_ply(t, "corpus.ply"); }), 0u);
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  const std::string path = temp_path("corpus.ply");
  write_ply(path, cloud);
  const std::string binary = testing::read_bytes(path);
  EXPECT_GT(testing::expect_parse_or_reject(binary, [](const std::string& t) { parse_ply(t, "corpus.ply"); }), 0u);
  std::filesystem::remove(path);
}

TEST(Ply, RealVelodyneScansMatchTheirPcdTwins) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"source", "target"}) {
    const std::string base = data + "/scans/velodyne_pair/" + name;
    const PointCloud ply = read_ply(base + ".ply");
    const PointCloud pcd = read_pcd(base + ".pcd");
    EXPECT_EQ(ply.size(), std::string(name) == "source" ? 69792u : 69088u);
    ASSERT_EQ(ply.size(), pcd.size());
    EXPECT_EQ(ply.points, pcd.points) << name;
    EXPECT_EQ(ply.intensity.size(), ply.size()) << "scalar_intensity is read as intensity";
  }
}

}  // namespace
}  // namespace semmap
