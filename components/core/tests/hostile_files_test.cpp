// Hostile files (issue 18): every reader refuses what is not a regular file, or is larger than the
// limit, with a ParseError naming the file; counts a file states are checked against the limits
// and the bytes present before anything is allocated. Memory findings assert the peak RSS of a
// child process (peak_rss.hpp).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <zlib.h>

#include "peak_rss.hpp"
#include "semmap/core/carmen.hpp"
#include "semmap/core/g2o.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/people_tracks.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/tum.hpp"

namespace semmap {
namespace {

namespace fs = std::filesystem;
using semmap::testing::ChildOutcome;
using semmap::testing::run_in_child;

constexpr double kMaxPeakRssMb = 300.0;

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("semmap_hostile_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::string fifo(const std::string& name) const {
    const std::string path = (dir_ / name).string();
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
    return path;
  }

  fs::path dir_;
};

// The reader, run in a child, must throw a ParseError naming `path` (and `needle`), quickly and
// within the memory bound.
void expect_refused(const std::string& path, const std::function<void()>& read, const std::string& needle = "") {
  const ChildOutcome outcome = run_in_child([&] {
    try {
      read();
    } catch (const ParseError& e) {
      if (e.file() != path) throw std::runtime_error("ParseError names " + e.file() + ": " + e.what());
      throw std::runtime_error(std::string("ParseError: ") + e.what());
    }
  });
  ASSERT_TRUE(outcome.threw()) << path << ": exit " << outcome.exit_code << " (killed: " << !outcome.exited << ")";
  EXPECT_EQ(outcome.message.rfind("ParseError: " + path + ":", 0), 0u) << outcome.message;
  if (!needle.empty()) {
    EXPECT_NE(outcome.message.find(needle), std::string::npos) << outcome.message;
  }
  EXPECT_LT(outcome.wall_s, 5.0) << outcome.message;
  EXPECT_LT(outcome.peak_rss_mb(), kMaxPeakRssMb) << outcome.message;
  std::printf("[ measured ] %s: refused in %.3f s, peak RSS %.0f MB\n", fs::path(path).filename().c_str(), outcome.wall_s,
              outcome.peak_rss_mb());
}

// Every file reader, by name, taking a path (and limits).
struct Reader {
  const char* name;
  std::function<void(const std::string&, const ResourceLimits&)> read;
};

const std::vector<Reader>& readers() {
  static const std::vector<Reader> all = {
      {"tum", [](const std::string& p, const ResourceLimits& l) { read_tum(p, l); }},
      {"kitti_bin", [](const std::string& p, const ResourceLimits& l) { read_kitti_bin(p, l); }},
      {"g2o", [](const std::string& p, const ResourceLimits& l) { read_g2o(p, l); }},
      {"carmen", [](const std::string& p, const ResourceLimits& l) { read_carmen(p, l); }},
      {"thor_csv", [](const std::string& p, const ResourceLimits& l) { read_thor_csv(p, l); }},
      {"eth_obsmat", [](const std::string& p, const ResourceLimits& l) { read_eth_obsmat(p, kEthSeqEthVideoFps, l); }},
      {"map_yaml", [](const std::string& p, const ResourceLimits& l) { read_map_server_yaml(p, l); }},
      {"pgm", [](const std::string& p, const ResourceLimits& l) { read_pgm(p, l); }},
      {"map_image", [](const std::string& p, const ResourceLimits& l) { read_map_image(p, l); }},
      {"pick_slots", [](const std::string& p, const ResourceLimits& l) { read_pick_slots(p, l); }},
      {"pcd", [](const std::string& p, const ResourceLimits& l) { read_pcd(p, l); }},
      {"ply", [](const std::string& p, const ResourceLimits& l) { read_ply(p, l); }},
  };
  return all;
}

TEST_F(HostileFiles, EveryReaderRefusesAFifoWithoutWaitingForAWriter) {
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    const std::string path = fifo(std::string(r.name) + ".fifo");
    expect_refused(path, [&] { r.read(path, default_resource_limits()); }, "not a regular file");
  }
}

TEST_F(HostileFiles, EveryReaderRefusesDevZero) {
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    expect_refused("/dev/zero", [&] { r.read("/dev/zero", default_resource_limits()); }, "not a regular file");
  }
}

TEST_F(HostileFiles, EveryReaderRefusesAFolder) {
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    const std::string path = dir_.string();
    expect_refused(path, [&] { r.read(path, default_resource_limits()); }, "not a regular file");
  }
}

TEST_F(HostileFiles, EveryReaderRefusesAFileOverMaxFileBytes) {
  ResourceLimits limits;
  limits.max_file_bytes = 100;
  const std::string path = write("big", std::string(101, '#'));
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    expect_refused(path, [&] { r.read(path, limits); }, "more than the limit max_file_bytes = 100 bytes");
  }
}

TEST_F(HostileFiles, MapYamlRefusesAnImageThatIsAFifo) {
  const std::string image = fifo("map.png");
  const std::string yaml = write("map.yaml", "image: map.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_refused(yaml, [&] { read_map_server_yaml(yaml); }, "is not a regular file");
}

// ---------------------------------------------------------------- PLY

TEST_F(HostileFiles, PlyElementOfNoPropertiesWithAHugeCountIsRefusedAtOnce) {
  for (const char* format : {"ascii", "binary_little_endian"}) {
    SCOPED_TRACE(format);
    const std::string path = write(std::string(format) + ".ply",
                                   std::string("ply\nformat ") + format +
                                       " 1.0\nelement junk 4611686018427387904\n"
                                       "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                       "end_header\n");
    expect_refused(path, [&] { read_ply(path); }, ":3: claims 4611686018427387904 rows of element junk");
  }
}

TEST_F(HostileFiles, PlyVertexCountBeyondTheLimitOrTheBytesIsRefused) {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
                             "property float z\nend_header\n";
  const std::string path = write("short.ply", header + "0 0 0\n");
  expect_refused(path, [&] { read_ply(path); }, ":3: claims 1000 rows of element vertex of at least 2 bytes each, but only 7 bytes follow");
  ResourceLimits limits;
  limits.max_cloud_points = 10;
  expect_refused(path, [&] { read_ply(path, limits); }, ":3: claims 1000 rows of element vertex, more than the limit of 10");
  // Binary zero-property rows cost no bytes: bounded by max_elements alone.
  const std::string binary = write("empty_rows.ply", "ply\nformat binary_little_endian 1.0\nelement junk 1000000\n"
                                                     "element vertex 0\nproperty float x\nproperty float y\n"
                                                     "property float z\nend_header\n");
  limits.max_elements = 1000;
  expect_refused(binary, [&] { read_ply(binary, limits); }, "more than the limit of 1000");
  EXPECT_EQ(read_ply(binary).size(), 0u);  // within the default limit: nothing to read, nothing read
}

TEST_F(HostileFiles, PlyLastAsciiRowWithoutNewlineStillFits) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 3";
  EXPECT_EQ(parse_ply(ply, "a.ply").size(), 1u);
}

// ---------------------------------------------------------------- PCD

std::string pcd_header(const std::string& width, const std::string& data, const std::string& size = "4 4 4") {
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + size + "\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + width +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nDATA " + data + "\n";
}

TEST_F(HostileFiles, PcdCompressedClaimingGigabytesIsRefusedBeforeAllocating) {
  // 99999999 points x 24 bytes = 2399999976 bytes claimed by 10 compressed bytes.
  std::string body = pcd_header("99999999", "binary_compressed", "8 8 8");
  const std::uint32_t sizes[2] = {10, 2399999976u};
  body.append(reinterpret_cast<const char*>(sizes), 8);
  body.append(10, '\0');
  const std::string path = write("bomb.pcd", body);
  expect_refused(path, [&] { read_pcd(path); }, "10 compressed bytes cannot hold 2399999976 bytes (LZF expands at most 88x)");
  ResourceLimits limits;
  limits.max_decompressed_bytes = 1 << 20;
  expect_refused(path, [&] { read_pcd(path, limits); },
                 "uncompressed size 2399999976 bytes is more than the limit max_decompressed_bytes = 1048576");
}

TEST_F(HostileFiles, PcdWidthOfTwoToTheSixtySecondIsRefused) {
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(data);
    const std::string path = write(std::string(data) + ".pcd", pcd_header("4611686018427387904", data) + "0 0 0\n");
    expect_refused(path, [&] { read_pcd(path); }, "claims 4611686018427387904 points, more than the limit of 100000000");
  }
  const std::string ascii = write("short.pcd", pcd_header("1000", "ascii") + "0 0 0\n");
  expect_refused(ascii, [&] { read_pcd(ascii); }, "claims 1000 points of at least 2 bytes each, but only 7 bytes follow");
}

TEST_F(HostileFiles, PcdFloatFieldsOfOneOrTwoBytesAreRefusedNamingFieldAndLine) {
  for (const char* size : {"1 4 4", "4 2 4"}) {
    SCOPED_TRACE(size);
    const std::string path = write("half.pcd", pcd_header("1", "ascii", size) + "0 0 0\n");
    const std::string field = size[0] == '1' ? "x" : "y";
    const std::string got = size[0] == '1' ? "1" : "2";
    expect_refused(path, [&] { read_pcd(path); }, ":4: field " + field + ": TYPE F needs SIZE 4 or 8, got " + got);
  }
}

// ---------------------------------------------------------------- CARMEN gzip

std::string gzip(const std::string& text) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, text.size()), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  zs.avail_in = static_cast<uInt>(text.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

std::string repeated(const std::string& line, std::size_t bytes) {
  std::string text;
  text.reserve(bytes + line.size());
  while (text.size() < bytes) text += line;
  return text;
}

TEST_F(HostileFiles, CarmenGzipBombStopsAtMaxDecompressedBytes) {
  // 8 MiB of comment lines in a few KiB of gzip; the limit is set to 1 MiB. Comments parse to
  // nothing, so the text's limit is what stops them (dense messages: the next test).
  const std::string path = write("bomb.gz", gzip(repeated("# 0 0 0 0 0 0 0 h 0\n", 8u << 20)));
  ResourceLimits limits;
  limits.max_decompressed_bytes = 1u << 20;
  expect_refused(path, [&] { read_carmen(path, limits); },
                 "gzip data inflates to more than the limit max_decompressed_bytes = 1048576 bytes");
}

TEST_F(HostileFiles, CarmenGzipIsParsedAsItInflatesAndRowsAreBounded) {
  const std::string text = repeated("ODOM 1 2 3 0 0 0 5 h 6\n", 1u << 20);  // lines cross inflate blocks
  const std::string path = write("log.gz", gzip(text));
  const CarmenLog log = read_carmen(path);
  EXPECT_EQ(log.odometry.size(), text.size() / 23);
  EXPECT_EQ(log.odometry.back().pose.x(), 1.0);
  ResourceLimits limits;
  limits.max_elements = 1000;
  expect_refused(path, [&] { read_carmen(path, limits); },
                 ":1001: more than the limit max_elements = 1000 FLASER and ODOM messages");
}

// A gzip file of `members` identical members, each `text` deflated: a bomb of members * text.size()
// bytes written in the time of one deflate.
void write_gzip_members(const std::string& path, const std::string& text, int members) {
  const std::string member = gzip(text);
  std::ofstream out(path, std::ios::binary);
  for (int i = 0; i < members; ++i) out << member;
}

TEST_F(HostileFiles, CarmenGzipBombOfDenseFlaserLinesIsBoundedByWhatItParsesTo) {
  // The red-team's bomb, scaled down: 32-byte FLASER lines parse to ~170 bytes each (the 1 GiB
  // version took 9.7 GB before). 30 MiB of text stays under the 32 MiB limit, so bounding the text
  // alone let the log grow to ~150 MB; now the parsed messages are charged against the limit.
  constexpr std::size_t kTextBytes = 30u << 20;
  const std::string line = "FLASER 2 0 0 0 0 0 0 0 0 0 h 0\n";
  const std::string block = repeated(line, (1u << 20) / line.size() * line.size());
  const std::string path = (dir_ / "dense.log.gz").string();
  write_gzip_members(path, block, static_cast<int>(kTextBytes / block.size()));
  ASSERT_LT(fs::file_size(path), 1u << 20);
  ResourceLimits limits;
  limits.max_decompressed_bytes = 32u << 20;
  const ChildOutcome baseline = run_in_child([] {});  // the test's own pages, in a child
  const ChildOutcome outcome = run_in_child([&] { read_carmen(path, limits); });
  ASSERT_TRUE(outcome.threw()) << "exit " << outcome.exit_code << " (killed: " << !outcome.exited << ")";
  EXPECT_EQ(outcome.message.rfind(path + ":", 0), 0u) << outcome.message;
  EXPECT_NE(outcome.message.find(": the parsed messages would take more than the limit max_decompressed_bytes = "
                                 "33554432 bytes of memory"),
            std::string::npos)
      << outcome.message;
  EXPECT_LT(outcome.wall_s, 5.0);
  // The log may hold 32 MiB, plus allocator slack and, under ASan, its redzones and quarantine
  // (measured: 27 MB over the baseline, 72 MB under ASan; the old code grew ~150 MB).
  const double grown_mb = outcome.peak_rss_mb() - baseline.peak_rss_mb();
  EXPECT_LT(grown_mb, 100.0) << outcome.message;
  std::printf("[ measured ] %s: refused in %.3f s, peak RSS %.0f MB (%.0f MB over the test's own)\n",
              fs::path(path).filename().c_str(), outcome.wall_s, outcome.peak_rss_mb(), grown_mb);
}

TEST_F(HostileFiles, CarmenLineWithoutEndIsRefusedOnceTooLong) {
  const std::string path = (dir_ / "one_line.log.gz").string();
  write_gzip_members(path, std::string(1u << 20, '0'), 4);  // 4 MiB, not one newline
  expect_refused(path, [&] { read_carmen(path); }, ":1: a line longer than 1048576 bytes");
  const std::string plain = write("long.log", "ODOM" + std::string(kCarmenMaxLineBytes, ' ') + "\n");
  expect_refused(plain, [&] { read_carmen(plain); }, ":1: a line longer than 1048576 bytes");
}

TEST_F(HostileFiles, CarmenSkippedKindsAreChargedToo) {
  // 100k distinct message kinds (skipped, counted by kind) of 8 bytes a line: ~100 bytes each.
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "K" + std::to_string(1000000 + i) + "\n";
  const std::string path = write("kinds.log", text);
  ResourceLimits limits;
  limits.max_decompressed_bytes = 1u << 20;
  expect_refused(path, [&] { read_carmen(path, limits); }, "more than the limit max_decompressed_bytes = 1048576 bytes of memory");
  EXPECT_EQ(read_carmen(path).skipped_messages.size(), 100000u);
}

// ---------------------------------------------------------------- images

std::string png_header(std::uint32_t width, std::uint32_t height) {
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (std::uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) png += static_cast<char>((v >> shift) & 0xff);
  }
  png += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit grey; the CRC and data are never reached
  return png;
}

TEST_F(HostileFiles, PngOf30000SquaredIsRefusedFromItsHeader) {
  const std::string path = write("huge.png", png_header(30000, 30000));
  expect_refused(path, [&] { read_map_image(path); },
                 "the image is 30000 x 30000 = 900000000 cells, more than the limit max_grid_cells = 100000000");
}

TEST_F(HostileFiles, BmpAndPgmSidesAreCheckedBeforeDecoding) {
  std::string bmp = "BM" + std::string(12, '\0');
  const std::uint32_t header[3] = {40, 20000, 0xFFFFFFFFu - 19999u};  // info header, width, height -20000 (top-down)
  bmp.append(reinterpret_cast<const char*>(header), sizeof(header));
  const std::string bmp_path = write("huge.bmp", bmp);
  expect_refused(bmp_path, [&] { read_map_image(bmp_path); }, "the image is 20000 x 20000 = 400000000 cells");
  const std::string pgm_path = write("huge.pgm", "P5\n40000 40000\n255\n");
  expect_refused(pgm_path, [&] { read_pgm(pgm_path); }, ":2: the image is 40000 x 40000 = 1600000000 cells");
  const std::string other = write("map.tif", "II*\0");
  expect_refused(other, [&] { read_map_image(other); }, "not a PGM, PNG or BMP image");
}

// ---------------------------------------------------------------- g2o, TUM, KITTI, JSON

TEST_F(HostileFiles, G2oInformationThatWouldOverflowIsRefusedNamingLine) {
  const std::string path = write("inf.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
                                            "EDGE_SE2 0 1 1 0 0 1e308 0 0 1 0 1\n");
  expect_refused(path, [&] { read_g2o(path); }, ":3: I11 = 1e308 is beyond the information limit of 1e150");
}

TEST(G2oWriter, RefusesNonFiniteNumbers) {
  PoseGraph graph;
  graph.vertices.push_back({});
  graph.vertices.back().T_world_vertex.translation().x() = std::numeric_limits<double>::infinity();
  const std::string path = (fs::temp_directory_path() / "semmap_inf.g2o").string();
  try {
    write_g2o(path, graph);
    FAIL() << "wrote a non-finite vertex";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0 has a pose that is not finite"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(HostileFiles, RowCountsAreBoundedByMaxElements) {
  ResourceLimits limits;
  limits.max_elements = 2;
  const std::string tum = write("t.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n3 0 0 0 0 0 0 1\n");
  expect_refused(tum, [&] { read_tum(tum, limits); }, ":3: more than the limit max_elements = 2 poses");
  const std::string thor = write("t.csv", "1,1,0,0,0,0\n2,1,0,0,0,0\n3,1,0,0,0,0\n");
  expect_refused(thor, [&] { read_thor_csv(thor, limits); }, ":3: more than the limit max_elements = 2 observations");
  const std::string g2o = write("t.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nVERTEX_SE2 2 0 0 0\n");
  expect_refused(g2o, [&] { read_g2o(g2o, limits); }, ":3: more than the limit max_elements = 2");
  const std::string kitti = write("t.bin", std::string(48, '\0'));
  ResourceLimits points;
  points.max_cloud_points = 2;
  expect_refused(kitti, [&] { read_kitti_bin(kitti, points); }, "claims 3 points (16-byte records), more than the limit of 2");
}

}  // namespace
}  // namespace semmap
