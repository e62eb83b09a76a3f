#include "semmap/core/map_server.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/occupancy_grid.hpp"

namespace semmap {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test (CTest may run the test cases of this program in parallel), removed
// at the end of the test.
struct TestDir {
  TestDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("semmap_map_server_test_" + std::string(info->test_suite_name()) + "_" + info->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TestDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;
  fs::path path;
};

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The ParseError message of f(), or "no error".
std::string parse_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

std::string pgm_p5(int width, int height, const std::vector<unsigned char>& pixels, int maxval = 255) {
  std::string bytes = "P5\n# a comment\n" + std::to_string(width) + " " + std::to_string(height) + "\n" +
                      std::to_string(maxval) + "\n";
  bytes.append(pixels.begin(), pixels.end());
  return bytes;
}

const char* const kValidYaml =
    "image: tiny.pgm\n"
    "resolution: 0.05\n"
    "origin: [-1.5, 2.0, 0.1]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n"
    "mode: trinary\n";

// The valid YAML with one line replaced (or removed when `line` is empty).
std::string yaml_with(const std::string& key, const std::string& line) {
  std::istringstream in(kValidYaml);
  std::string out;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind(key + ":", 0) == 0) {
      if (!line.empty()) out += line + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

// ---- A minimal PNG encoder (stored deflate blocks), to test the OpenCV path without OpenCV here.

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

std::string png_chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
}

// color_type: 0 grey, 2 RGB, 4 grey + alpha, 6 RGBA; 8-bit samples, rows top first.
std::string encode_png(int width, int height, int color_type, const std::vector<unsigned char>& samples) {
  const int channels = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
  std::string raw;
  for (int row = 0; row < height; ++row) {
    raw += '\0';  // filter: none
    const auto begin = samples.begin() + static_cast<std::ptrdiff_t>(row) * width * channels;
    raw.append(begin, begin + width * channels);
  }
  std::string zlib = "\x78\x01";
  for (std::size_t at = 0; at < raw.size() || at == 0; at += 65535) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    zlib += static_cast<char>(at + n >= raw.size() ? 1 : 0);
    zlib += {static_cast<char>(n & 0xff), static_cast<char>(n >> 8), static_cast<char>(~n & 0xff),
             static_cast<char>((~n >> 8) & 0xff)};
    zlib += raw.substr(at, n);
    if (raw.empty()) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  zlib += be32((b << 16) | a);
  std::string ihdr = be32(static_cast<std::uint32_t>(width)) + be32(static_cast<std::uint32_t>(height));
  ihdr += {8, static_cast<char>(color_type), 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", zlib) + png_chunk("IEND", "");
}

MapMetadata metadata(MapMode mode, bool negate, double occupied = 0.65, double free = 0.196) {
  MapMetadata md;
  md.mode = mode;
  md.negate = negate;
  md.occupied_thresh = occupied;
  md.free_thresh = free;
  return md;
}

MapImage image_of(int width, int height, int channels, std::vector<std::uint16_t> samples, int maxval = 255) {
  MapImage image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.maxval = maxval;
  image.samples = std::move(samples);
  return image;
}

// ================================================================ PGM

TEST(Pgm, ParsesBinaryWithCommentsTopRowFirst) {
  const std::string bytes = "P5\n# CREATOR: test\n# second comment\n3 2 # trailing comment\n255\n" +
                            std::string("\x00\x01\x02\xfd\xfe\xff", 6);
  const MapImage image = parse_pgm(bytes, "a.pgm");
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.channels, 1);
  EXPECT_EQ(image.maxval, 255);
  EXPECT_EQ(image.samples, (std::vector<std::uint16_t>{0, 1, 2, 253, 254, 255}));
  // Bytes after the raster (a further image, per Netpbm) are ignored.
  EXPECT_EQ(parse_pgm(bytes + "P5 1 1 255 x", "a.pgm").samples.size(), 6u);
}

TEST(Pgm, ParsesPlain) {
  const MapImage image = parse_pgm("P2\n# plain\n2 3\n10\n0 1\n2 3 # comment\n\t9 10\n", "a.pgm");
  EXPECT_EQ(image.width, 2);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.maxval, 10);
  EXPECT_EQ(image.samples, (std::vector<std::uint16_t>{0, 1, 2, 3, 9, 10}));
  EXPECT_EQ(parse_pgm("P2 1 1 255 7", "b.pgm").samples, (std::vector<std::uint16_t>{7}));  // no final newline
}

TEST(Pgm, RejectsBadHeadersWithFileAndLine) {
  auto error = [](const std::string& bytes) { return parse_error([&] { parse_pgm(bytes, "bad.pgm"); }); };
  EXPECT_EQ(error(""), "bad.pgm:1: not a PGM: expected magic P5 (binary) or P2 (plain), got ''");
  EXPECT_EQ(error("P6\n1 1\n255\nabc"), "bad.pgm:1: not a PGM: expected magic P5 (binary) or P2 (plain), got 'P6'");
  EXPECT_EQ(error("P55\n1 1\n255\nabc"), "bad.pgm:1: not a PGM: magic 'P55' is not followed by whitespace");
  EXPECT_EQ(error("P5\n# c\nx 1\n255\n\x01"), "bad.pgm:3: width must be a non-negative integer, got 'x'");
  EXPECT_EQ(error("P5\n2 -1\n255\n\x01"), "bad.pgm:2: height must be a non-negative integer, got '-1'");
  EXPECT_EQ(error("P5\n2 1.5\n255\n\x01"), "bad.pgm:2: height must be a non-negative integer, got '1.5'");
  EXPECT_EQ(error("P5\n99999999999999999999 1\n255\n"), "bad.pgm:2: width 99999999999999999999 is larger than 1048576");
  EXPECT_EQ(error("P5\n0 4\n255\n"), "bad.pgm:2: width and height must be > 0 (got 0 x 4)");
  EXPECT_EQ(error("P5\n1 1\n0\n\x00"), "bad.pgm:3: maxval must be in [1, 255] (got 0)");
  EXPECT_EQ(error("P5\n1 1\n65535\n\x00\x00"),
            "bad.pgm:3: 16-bit PGM (maxval 65535) is not supported: maxval must be <= 255");
  EXPECT_EQ(error("P5\n1 1\n"), "bad.pgm:3: truncated: missing maxval");
  EXPECT_EQ(error("P5\n1 1\n255#x\n\x00"), "bad.pgm:3: maxval must be followed by one whitespace byte, got '#x'");
  EXPECT_EQ(error("P2\n2 1\n10\n3 11\n"), "bad.pgm:4: pixel (1, 0) 11 is larger than 10");
  EXPECT_EQ(error(pgm_p5(2, 1, {3, 9}, 8)), "bad.pgm: pixel (1, 0) = 9 exceeds maxval 8");
}

TEST(Pgm, RejectsTruncatedPixelData) {
  auto error = [](const std::string& bytes) { return parse_error([&] { parse_pgm(bytes, "short.pgm"); }); };
  EXPECT_EQ(error(pgm_p5(3, 2, {1, 2, 3, 4, 5})), "short.pgm: truncated pixel data: expected 6 bytes (3 x 2), found 5");
  EXPECT_EQ(error("P5\n3 2\n255"), "short.pgm:3: truncated: no pixel data after the header");
  // A header claiming a huge image is rejected before anything is allocated.
  EXPECT_EQ(error("P5\n1048576 1048576\n255\n\x01"),
            "short.pgm:2: the image is 1048576 x 1048576 = 1099511627776 cells, more than the limit max_grid_cells = "
            "100000000");
  EXPECT_EQ(error("P5\n2000 2000\n255\n\x01"), "short.pgm: truncated pixel data: expected 4000000 bytes (2000 x 2000), found 1");
  EXPECT_EQ(error("P2\n2 2\n255\n1 2 3\n"), "short.pgm:5: truncated pixel data: 3 of 4 values");
  EXPECT_EQ(error("P2\n100 100\n255\n1 2 3\n"),
            "short.pgm:3: truncated pixel data: 10000 values cannot fit in the remaining 7 bytes");
}

TEST(Pgm, CorpusEveryTruncationAndMutationParsesOrIsRejected) {
  std::vector<unsigned char> pixels;
  for (int i = 0; i < 24; ++i) pixels.push_back(static_cast<unsigned char>(i * 11));
  const std::string binary = pgm_p5(6, 4, pixels);
  ASSERT_NO_THROW(parse_pgm(binary, "tiny.pgm"));
  const std::size_t rejected_binary =
      semmap::testing::expect_parse_or_reject(binary, [](const std::string& s) { parse_pgm(s, "tiny.pgm"); });
  EXPECT_GT(rejected_binary, 0u);

  std::string plain = "P2\n# plain\n6 4\n255\n";
  for (int i = 0; i < 24; ++i) plain += std::to_string(i * 11) + (i % 6 == 5 ? "\n" : " ");
  ASSERT_NO_THROW(parse_pgm(plain, "tiny.pgm"));
  const std::size_t rejected_plain =
      semmap::testing::expect_parse_or_reject(plain, [](const std::string& s) { parse_pgm(s, "tiny.pgm"); });
  EXPECT_GT(rejected_plain, 0u);
  std::cout << "[ measured ] PGM corpus rejected: binary " << rejected_binary << ", plain " << rejected_plain << "\n";
}

// ================================================================ map YAML

TEST(MapYaml, ParsesEveryKey) {
  const MapMetadata md = parse_map_metadata(kValidYaml, "/maps/site/map.yaml");
  EXPECT_EQ(md.image_path, "/maps/site/tiny.pgm");
  EXPECT_EQ(md.image_line, 1u);
  EXPECT_EQ(md.resolution_m, 0.05);
  EXPECT_EQ(md.origin_x_m, -1.5);
  EXPECT_EQ(md.origin_y_m, 2.0);
  EXPECT_EQ(md.origin_yaw_rad, 0.1);
  EXPECT_FALSE(md.negate);
  EXPECT_EQ(md.occupied_thresh, 0.65);
  EXPECT_EQ(md.free_thresh, 0.196);
  EXPECT_EQ(md.mode, MapMode::kTrinary);

  // Block list, booleans for negate, '+' signs, an absolute image path; mode defaults to trinary.
  const MapMetadata other = parse_map_metadata(
      "# comment\nfree_thresh: +0.1\nimage: \"/abs/m.png\"\nresolution: 1e-1\norigin:\n  - 1\n  - -2\n  - 0\n"
      "negate: true\noccupied_thresh: 1\n",
      "map.yaml");
  EXPECT_EQ(other.image_path, "/abs/m.png");
  EXPECT_EQ(other.image_line, 3u);
  EXPECT_EQ(other.resolution_m, 0.1);
  EXPECT_EQ(other.origin_y_m, -2);
  EXPECT_TRUE(other.negate);
  EXPECT_EQ(other.free_thresh, 0.1);
  EXPECT_EQ(other.occupied_thresh, 1.0);
  EXPECT_EQ(other.mode, MapMode::kTrinary);
  EXPECT_EQ(parse_map_metadata(yaml_with("mode", "mode: scale"), "m.yaml").mode, MapMode::kScale);
  EXPECT_EQ(parse_map_metadata(yaml_with("mode", "mode: raw"), "m.yaml").mode, MapMode::kRaw);
  EXPECT_TRUE(parse_map_metadata(yaml_with("negate", "negate: 1"), "m.yaml").negate);
  EXPECT_FALSE(parse_map_metadata(yaml_with("negate", "negate: false"), "m.yaml").negate);
  // Without a folder in the YAML's path the image path stays as written.
  EXPECT_EQ(parse_map_metadata(kValidYaml, "map.yaml").image_path, "tiny.pgm");
}

TEST(MapYaml, RejectsMissingKeys) {
  for (const std::string key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    const std::string message = parse_error([&] { parse_map_metadata(yaml_with(key, ""), "m.yaml"); });
    EXPECT_EQ(message.rfind("m.yaml:1: missing required key '" + key + "'", 0), 0u) << message;
  }
}

TEST(MapYaml, RejectsUnknownKeyNamingItAndItsLine) {
  EXPECT_EQ(parse_error([] { parse_map_metadata(std::string(kValidYaml) + "occupied_threshold: 0.7\n", "m.yaml"); }),
            "m.yaml:8: unknown key 'occupied_threshold' (expected one of: image resolution origin negate "
            "occupied_thresh free_thresh mode)");
  EXPECT_EQ(parse_error([] { parse_map_metadata(yaml_with("negate", "Negate: 0"), "m.yaml"); }).substr(0, 31),
            "m.yaml:4: unknown key 'Negate' ");
}

TEST(MapYaml, RejectsBadValuesWithFileAndLine) {
  auto error = [](const std::string& key, const std::string& line) {
    return parse_error([&] { parse_map_metadata(yaml_with(key, line), "m.yaml"); });
  };
  // yaml_with appends a replaced line at the place of the old one: line numbers are kept.
  EXPECT_EQ(error("resolution", "resolution: 0"), "m.yaml:2: resolution must be > 0 m, got '0'");
  EXPECT_EQ(error("resolution", "resolution: -0.05"), "m.yaml:2: resolution must be > 0 m, got '-0.05'");
  EXPECT_EQ(error("resolution", "resolution: fine"), "m.yaml:2: resolution: expected a finite number, got 'fine'");
  EXPECT_EQ(error("resolution", "resolution: nan"), "m.yaml:2: resolution: expected a finite number, got 'nan'");
  EXPECT_EQ(error("resolution", "resolution: 1e309"), "m.yaml:2: resolution: expected a finite number, got '1e309'");
  EXPECT_EQ(error("resolution", "resolution:"), "m.yaml:2: resolution: expected a number, got nothing");
  EXPECT_EQ(error("origin", "origin: [1, 2]"),
            "m.yaml:3: origin must be a list of 3 numbers [x_m, y_m, yaw_rad], got a list of 2");
  EXPECT_EQ(error("origin", "origin: [1, 2, 3, 4]"),
            "m.yaml:3: origin must be a list of 3 numbers [x_m, y_m, yaw_rad], got a list of 4");
  EXPECT_EQ(error("origin", "origin: 5"), "m.yaml:3: origin must be a list of 3 numbers [x_m, y_m, yaw_rad], got '5'");
  EXPECT_EQ(error("origin", "origin: [1, x, 3]"), "m.yaml:3: origin[1]: expected a finite number, got 'x'");
  EXPECT_EQ(error("origin", "origin: [1, 2, [3]]"), "m.yaml:3: origin[2]: expected a number, got a list");
  EXPECT_EQ(error("negate", "negate: 2"), "m.yaml:4: negate: expected 0 or 1 (or false / true), got '2'");
  EXPECT_EQ(error("occupied_thresh", "occupied_thresh: 1.5"), "m.yaml:5: occupied_thresh must be in [0, 1], got '1.5'");
  EXPECT_EQ(error("free_thresh", "free_thresh: -0.1"), "m.yaml:6: free_thresh must be in [0, 1], got '-0.1'");
  EXPECT_EQ(error("free_thresh", "free_thresh: 0.65"), "m.yaml:6: free_thresh (0.65) must be < occupied_thresh (0.65)");
  EXPECT_EQ(error("free_thresh", "free_thresh: 0.8"), "m.yaml:6: free_thresh (0.8) must be < occupied_thresh (0.65)");
  EXPECT_EQ(error("mode", "mode: ternary"), "m.yaml:7: mode: expected trinary, scale or raw, got 'ternary'");
  EXPECT_EQ(error("image", "image: \"\""), "m.yaml:1: image: expected a file name, got ''");
  EXPECT_EQ(error("image", "image: [a.pgm]"), "m.yaml:1: image: expected a file name, got a list");

  auto text_error = [](const std::string& text) { return parse_error([&] { parse_map_metadata(text, "m.yaml"); }); };
  EXPECT_EQ(text_error(std::string(kValidYaml) + "resolution: 0.1\n"), "m.yaml:8: duplicate key 'resolution'");
  EXPECT_EQ(text_error(""), "m.yaml:1: empty: expected a mapping with the keys image resolution origin negate "
                            "occupied_thresh free_thresh mode");
  EXPECT_EQ(text_error("- image\n- resolution\n"), "m.yaml:1: expected a mapping of keys to values, got a list");
  EXPECT_EQ(text_error(std::string(kValidYaml) + "---\n" + kValidYaml), "m.yaml:9: more than one YAML document");
  EXPECT_EQ(text_error("image: [a\nresolution: 1\n").rfind("m.yaml:", 0), 0u);
  EXPECT_NE(text_error("image: [a\nresolution: 1\n").find("not valid YAML"), std::string::npos);
}

TEST(MapYaml, MissingOrUnreadableImageNamesThePath) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  const std::string yaml = (dir / "map.yaml").string();
  const std::string image = (dir / "tiny.pgm").string();
  EXPECT_EQ(parse_error([&] { parse_map_server_yaml(kValidYaml, yaml); }),
            yaml + ":1: image '" + image + "' does not exist");
  fs::create_directory(image);
  EXPECT_EQ(parse_error([&] { parse_map_server_yaml(kValidYaml, yaml); }),
            yaml + ":1: image '" + image + "' is not a regular file");
  fs::remove(image);
  write_file(image, "P5\n2 2\n255\n\x01");  // truncated: the error names the image itself
  EXPECT_EQ(parse_error([&] { parse_map_server_yaml(kValidYaml, yaml); }),
            image + ": truncated pixel data: expected 4 bytes (2 x 2), found 1");
  const std::string png = (dir / "broken.png").string();
  // A 2 x 2 IHDR (so the size check passes), then no valid chunk.
  write_file(png, std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x02\0\0\0\x02\x08\0\0\0\0", 29) + "not really");
  EXPECT_EQ(parse_error([&] { parse_map_server_yaml(yaml_with("image", "image: broken.png"), yaml); }),
            png + ": cannot decode the image (damaged, or not a format OpenCV reads)");
  write_file(png, std::string("\x89PNG\r\n\x1a\n", 8) + "not really");
  EXPECT_EQ(parse_error([&] { parse_map_server_yaml(yaml_with("image", "image: broken.png"), yaml); }),
            png + ": PNG without an IHDR header chunk");
  EXPECT_EQ(parse_error([&] { read_map_server_yaml((dir / "absent.yaml").string()); }),
            (dir / "absent.yaml").string() + ": cannot open the file: No such file or directory");
}

TEST(MapYaml, ImagePathIsRelativeToTheYamlFolder) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  fs::create_directories(dir / "maps" / "images");
  write_file(dir / "maps" / "images" / "m.pgm", pgm_p5(1, 1, {254}));
  write_file(dir / "maps" / "m.yaml", yaml_with("image", "image: images/m.pgm"));
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir);  // the working directory must not matter
  const OccupancyGrid grid = read_map_server_yaml("maps/m.yaml");
  fs::current_path(old_cwd);
  EXPECT_EQ(grid.cells, (std::vector<std::int8_t>{0}));
  // An absolute image path is used as written.
  write_file(dir / "other.yaml", yaml_with("image", "image: " + (dir / "maps" / "images" / "m.pgm").string()));
  EXPECT_EQ(read_map_server_yaml((dir / "other.yaml").string()).cells, (std::vector<std::int8_t>{0}));
}

TEST(MapYaml, CorpusEveryTruncationAndMutationParsesOrIsRejected) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  write_file(dir / "tiny.pgm", pgm_p5(3, 2, {0, 205, 254, 254, 0, 205}));
  const std::string yaml = (dir / "map.yaml").string();
  ASSERT_EQ(parse_map_server_yaml(kValidYaml, yaml).cells.size(), 6u);
  const std::size_t rejected = semmap::testing::expect_parse_or_reject(
      kValidYaml, [&](const std::string& text) { parse_map_server_yaml(text, yaml); });
  EXPECT_GT(rejected, 0u);
  std::cout << "[ measured ] map YAML corpus rejected " << rejected << "\n";
}

// ================================================================ pixels -> cells

TEST(MapServer, TrinaryThresholdsAreStrictAndRowsAreFlipped) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  // maxval 5: p = (5 - v) / 5 is exact, so the thresholds 0.6 and 0.2 are hit exactly.
  write_file(dir / "t.pgm", pgm_p5(3, 2, {0, 1, 2, 3, 4, 5}, 5));
  write_file(dir / "t.yaml", "image: t.pgm\nresolution: 0.25\norigin: [1, 2, 0]\nnegate: 0\n"
                             "occupied_thresh: 0.6\nfree_thresh: 0.2\n");
  const OccupancyGrid grid = read_map_server_yaml((dir / "t.yaml").string());
  ASSERT_EQ(grid.width, 3);
  ASSERT_EQ(grid.height, 2);
  EXPECT_EQ(grid.resolution_m, 0.25);
  EXPECT_EQ(grid.origin_x_m, 1);
  EXPECT_EQ(grid.origin_y_m, 2);
  // Image top row (v = 0, 1, 2: p = 1, 0.8, 0.6) is grid row 1; p == occupied_thresh is not occupied.
  EXPECT_EQ(grid.at(0, 1), 100);
  EXPECT_EQ(grid.at(1, 1), 100);
  EXPECT_EQ(grid.at(2, 1), -1);
  // Bottom row (v = 3, 4, 5: p = 0.4, 0.2, 0): p == free_thresh is not free.
  EXPECT_EQ(grid.at(0, 0), -1);
  EXPECT_EQ(grid.at(1, 0), -1);
  EXPECT_EQ(grid.at(2, 0), 0);
  EXPECT_FALSE(grid.Validate());
}

TEST(MapServer, NegateMakesBlackFree) {
  const MapImage image = image_of(3, 1, 1, {0, 205, 255});
  const OccupancyGrid plain = to_occupancy_grid(image, metadata(MapMode::kTrinary, false));
  const OccupancyGrid negated = to_occupancy_grid(image, metadata(MapMode::kTrinary, true));
  EXPECT_EQ(plain.cells, (std::vector<std::int8_t>{100, -1, 0}));
  // negate: p = v / 255: 0 -> 0 free, 205 -> 0.804 occupied, 255 -> 1 occupied.
  EXPECT_EQ(negated.cells, (std::vector<std::int8_t>{0, 100, 100}));
}

TEST(MapServer, ScaleModeIsLinearBetweenThresholdsAndTransparentIsUnknown) {
  // Grey + alpha; free 0.2, occupied 0.8: p = (255 - v) / 255.
  const MapImage image = image_of(6, 1, 2, {0, 255, 153, 255, 102, 255, 255, 255, 255, 254, 204, 255});
  const OccupancyGrid grid = to_occupancy_grid(image, metadata(MapMode::kScale, false, 0.8, 0.2));
  // v 0 -> p 1 occupied; 153 -> 0.4 -> rint(33.3) = 33; 102 -> 0.6 -> rint(66.7) = 67; 255 -> free;
  // alpha 254 -> unknown even though white; 204 -> p 0.2 = free_thresh -> 0 from the formula.
  EXPECT_EQ(grid.cells, (std::vector<std::int8_t>{100, 33, 67, 0, -1, 0}));
  const OccupancyGrid negated = to_occupancy_grid(image, metadata(MapMode::kScale, true, 0.8, 0.2));
  EXPECT_EQ(negated.cells, (std::vector<std::int8_t>{0, 67, 33, 100, -1, 100}));
}

TEST(MapServer, RawModeKeepsValuesInZeroToHundredAndIgnoresNegate) {
  const MapImage image = image_of(6, 1, 1, {0, 1, 50, 100, 101, 255});
  for (bool negate : {false, true}) {
    EXPECT_EQ(to_occupancy_grid(image, metadata(MapMode::kRaw, negate)).cells,
              (std::vector<std::int8_t>{0, 1, 50, 100, -1, -1}));
  }
  // 16-bit samples are scaled to 0..255 first.
  const MapImage wide = image_of(2, 1, 1, {12850, 65535}, 65535);
  EXPECT_EQ(to_occupancy_grid(wide, metadata(MapMode::kRaw, false)).cells, (std::vector<std::int8_t>{50, -1}));
}

TEST(MapServer, ColourIsAveragedAndTrinaryAveragesAlphaIn) {
  const MapImage rgb = image_of(3, 1, 3, {255, 0, 0, 255, 255, 0, 255, 255, 200});
  // Means 85 (p 0.667), 170 (p 0.333), 236.7 (p 0.072).
  EXPECT_EQ(to_occupancy_grid(rgb, metadata(MapMode::kTrinary, false)).cells, (std::vector<std::int8_t>{100, -1, 0}));
  const MapImage rgba = image_of(3, 1, 4, {0, 0, 0, 255, 0, 0, 0, 0, 255, 255, 255, 0});
  // map_server's quirk: mean of R, G, B, A: 63.75 (p 0.75), 0 (p 1), 191.25 (p 0.25).
  EXPECT_EQ(to_occupancy_grid(rgba, metadata(MapMode::kTrinary, false)).cells, (std::vector<std::int8_t>{100, 100, -1}));
  // Scale mode leaves alpha out of the mean and makes non-opaque pixels unknown.
  EXPECT_EQ(to_occupancy_grid(rgba, metadata(MapMode::kScale, false)).cells, (std::vector<std::int8_t>{100, -1, -1}));
  EXPECT_THROW(to_occupancy_grid(image_of(2, 2, 1, {0, 0, 0}), metadata(MapMode::kTrinary, false)),
               std::invalid_argument);
}

TEST(MapServer, ReadsPngThroughOpenCvInRgbOrder) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  write_file(dir / "rgb.png", encode_png(2, 1, 2, {10, 20, 30, 255, 255, 200}));
  const MapImage rgb = read_map_image((dir / "rgb.png").string());
  EXPECT_EQ(rgb.channels, 3);
  EXPECT_EQ(rgb.maxval, 255);
  EXPECT_EQ(rgb.samples, (std::vector<std::uint16_t>{10, 20, 30, 255, 255, 200}));

  write_file(dir / "rgba.png", encode_png(3, 1, 6, {0, 0, 0, 255, 0, 0, 0, 0, 255, 255, 255, 0}));
  write_file(dir / "rgba.yaml", yaml_with("image", "image: rgba.png"));
  EXPECT_EQ(read_map_server_yaml((dir / "rgba.yaml").string()).cells, (std::vector<std::int8_t>{100, 100, -1}));

  // Grey, 2 rows: the top image row becomes grid row 1.
  write_file(dir / "grey.png", encode_png(2, 2, 0, {0, 0, 254, 205}));
  write_file(dir / "grey.yaml", yaml_with("image", "image: grey.png"));
  const OccupancyGrid grey = read_map_server_yaml((dir / "grey.yaml").string());
  EXPECT_EQ(grey.cells, (std::vector<std::int8_t>{0, -1, 100, 100}));

  // Grey + alpha (OpenCV hands it over as 4 channels): (3 g + a) / 4 as map_server computes it.
  write_file(dir / "ga.png", encode_png(2, 1, 4, {255, 255, 255, 0}));
  write_file(dir / "ga.yaml", yaml_with("image", "image: ga.png"));
  EXPECT_EQ(read_map_server_yaml((dir / "ga.yaml").string()).cells, (std::vector<std::int8_t>{0, -1}));
}

TEST(MapServer, PlainPgmMapThroughYaml) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  write_file(dir / "tiny.pgm", "P2\n2 1\n255\n0 254\n");
  write_file(dir / "map.yaml", kValidYaml);
  EXPECT_EQ(read_map_server_yaml((dir / "map.yaml").string()).cells, (std::vector<std::int8_t>{100, 0}));
}

// ================================================================ writer

OccupancyGrid trinary_grid() {
  OccupancyGrid grid;
  grid.width = 5;
  grid.height = 3;
  grid.resolution_m = 0.05;
  grid.origin_x_m = -12.345678901234567;
  grid.origin_y_m = 1e-7;
  grid.origin_yaw_rad = -0.3;
  for (int i = 0; i < 15; ++i) grid.cells.push_back(std::array<std::int8_t, 3>{-1, 0, 100}[(i * 7) % 3]);
  return grid;
}

TEST(MapServer, WriteThenReadGivesBackTrinaryGridsExactly) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  const OccupancyGrid grid = trinary_grid();
  write_map_server((dir / "out.yaml").string(), grid);
  ASSERT_TRUE(fs::exists(dir / "out.pgm"));
  const OccupancyGrid back = read_map_server_yaml((dir / "out.yaml").string());
  EXPECT_EQ(back.width, grid.width);
  EXPECT_EQ(back.height, grid.height);
  EXPECT_EQ(back.resolution_m, grid.resolution_m);
  EXPECT_EQ(back.origin_x_m, grid.origin_x_m);
  EXPECT_EQ(back.origin_y_m, grid.origin_y_m);
  EXPECT_EQ(back.origin_yaw_rad, grid.origin_yaw_rad);
  EXPECT_EQ(back.cells, grid.cells);
}

TEST(MapServer, WriterFollowsMapSaver) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  OccupancyGrid grid;
  grid.width = 4;
  grid.height = 2;
  grid.resolution_m = 0.1;
  grid.cells = {-1, 0, 25, 26, 64, 65, 100, 50};  // row 0 (lowest y) first
  write_map_server((dir / "saved.yaml").string(), grid);
  EXPECT_EQ(read_file(dir / "saved.yaml"),
            "image: \"saved.pgm\"\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\nmode: trinary\n");
  const MapImage image = read_pgm((dir / "saved.pgm").string());
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 2);
  // Top image row = grid row 1: 64 -> unknown, 65 and 100 -> black, 50 -> unknown.
  EXPECT_EQ(image.samples, (std::vector<std::uint16_t>{205, 0, 0, 205, 205, 254, 254, 205}));
  EXPECT_EQ(read_file(dir / "saved.pgm").rfind("P5\n# CREATOR: semmap write_map_server 0.100 m/pix\n4 2\n255\n", 0), 0u);
}

TEST(MapServer, WriterRejectsInvalidGrids) {
  const TestDir test_dir;
  const fs::path& dir = test_dir.path;
  const std::string path = (dir / "bad.yaml").string();
  OccupancyGrid grid = trinary_grid();
  grid.cells.pop_back();
  EXPECT_THROW(write_map_server(path, grid), std::invalid_argument);
  grid = trinary_grid();
  grid.cells[3] = -5;
  EXPECT_THROW(write_map_server(path, grid), std::invalid_argument);
  EXPECT_THROW(write_map_server(path, OccupancyGrid{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(write_map_server((dir / "no" / "such" / "dir.yaml").string(), trinary_grid()), std::runtime_error);
}

// ================================================================ real maps

struct CellCounts {
  std::size_t occupied = 0, free = 0, unknown = 0, other = 0;
};

CellCounts count_cells(const OccupancyGrid& grid) {
  CellCounts counts;
  for (std::int8_t c : grid.cells) {
    if (c == OccupancyGrid::kOccupied) {
      ++counts.occupied;
    } else if (c == OccupancyGrid::kFree) {
      ++counts.free;
    } else if (c == OccupancyGrid::kUnknown) {
      ++counts.unknown;
    } else {
      ++counts.other;
    }
  }
  return counts;
}

void print_counts(const std::string& name, const OccupancyGrid& grid, const CellCounts& c) {
  const double n = static_cast<double>(grid.cells.size());
  std::cout << "[ measured ] " << name << ": " << grid.width << " x " << grid.height << " cells, occupied "
            << c.occupied << " (" << 100.0 * c.occupied / n << " %), free " << c.free << " (" << 100.0 * c.free / n
            << " %), unknown " << c.unknown << " (" << 100.0 * c.unknown / n << " %)\n";
}

TEST(RealMaps, ArlaWarehousePngWithNegate) {
  SEMMAP_REQUIRE_SHARED_DATA(dir);
  const std::string yaml = dir + "/maps/arla_warehouse/arla_state.yaml";
  const auto start = std::chrono::steady_clock::now();
  const OccupancyGrid grid = read_map_server_yaml(yaml);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Printed, not asserted: a shared 2-core machine took 0.39 s and 1.36 s in two runs of one day
  // (load times belong in benchmarks, not in pass/fail).
  std::cout << "[ measured ] reading arla_state.yaml + arla_orig.png took " << seconds * 1e3 << " ms\n";
  EXPECT_EQ(grid.width, 1351);
  EXPECT_EQ(grid.height, 2017);
  EXPECT_EQ(grid.resolution_m, 0.05);
  EXPECT_EQ(grid.origin_x_m, -15.0);
  EXPECT_EQ(grid.origin_y_m, -40.0);
  EXPECT_EQ(grid.origin_yaw_rad, 0.0);
  EXPECT_FALSE(grid.Validate());

  // The PNG is RGB with three colours only (counted independently, with a separate decoder):
  // black (0,0,0) 729170 px, grey (127,127,127) 1985936 px, white 9861 px.
  const MapImage image = read_map_image(dir + "/maps/arla_warehouse/arla_orig.png");
  ASSERT_EQ(image.channels, 3);
  std::size_t black = 0, grey = 0, white = 0;
  for (std::size_t i = 0; i < image.samples.size(); i += 3) {
    const std::uint16_t v = image.samples[i];
    ASSERT_TRUE(image.samples[i + 1] == v && image.samples[i + 2] == v && (v == 0 || v == 127 || v == 255));
    (v == 0 ? black : v == 127 ? grey : white) += 1;
  }
  EXPECT_EQ(black, 729170u);
  EXPECT_EQ(grey, 1985936u);
  EXPECT_EQ(white, 9861u);

  // negate 1: p = v / 255. Black (p 0) is free, as the data README says; but this YAML's
  // occupied_thresh 0.35 makes the grey background (p 0.498) occupied too, so map_server reads
  // no unknown cells at all and most cells occupied.
  const CellCounts c = count_cells(grid);
  print_counts("arla (negate 1, occupied_thresh 0.35)", grid, c);
  EXPECT_EQ(c.free, black);
  EXPECT_EQ(c.occupied, grey + white);
  EXPECT_EQ(c.unknown, 0u);
  EXPECT_EQ(c.other, 0u);
  // The free space (black) is ~27 % of the image.
  const double free_fraction = static_cast<double>(c.free) / static_cast<double>(grid.cells.size());
  EXPECT_GT(free_fraction, 0.2);
  EXPECT_LT(free_fraction, 0.35);

  // With map_saver's occupied_thresh 0.65 instead, grey is unknown and only white is occupied:
  // the walls and rack pillars, 0.36 % of the cells.
  std::ifstream in(yaml);
  std::stringstream text;
  text << in.rdbuf();
  MapMetadata md = parse_map_metadata(text.str(), yaml);
  md.occupied_thresh = 0.65;
  const OccupancyGrid relabelled = to_occupancy_grid(image, md);
  const CellCounts r = count_cells(relabelled);
  print_counts("arla (negate 1, occupied_thresh 0.65)", relabelled, r);
  EXPECT_EQ(r.free, black);
  EXPECT_EQ(r.unknown, grey);
  EXPECT_EQ(r.occupied, white);
}

TEST(RealMaps, WillowGaragePgm) {
  SEMMAP_REQUIRE_SHARED_DATA(dir);
  const OccupancyGrid grid = read_map_server_yaml(dir + "/maps/willow_garage/willow-2010-02-18-0.10.yaml");
  EXPECT_EQ(grid.width, 566);
  EXPECT_EQ(grid.height, 608);
  EXPECT_EQ(grid.resolution_m, 0.1);
  EXPECT_EQ(grid.origin_x_m, 0.0);
  EXPECT_EQ(grid.origin_y_m, 0.0);
  EXPECT_EQ(grid.origin_yaw_rad, 0.0);
  EXPECT_FALSE(grid.Validate());
  const CellCounts c = count_cells(grid);
  print_counts("willow-2010-02-18-0.10 (negate 0)", grid, c);
  EXPECT_EQ(c.other, 0u);
  EXPECT_GT(c.occupied, 0u);
  EXPECT_GT(c.free, 0u);
  EXPECT_GT(c.unknown, 0u);
  const double occupied_fraction = static_cast<double>(c.occupied) / static_cast<double>(grid.cells.size());
  // Dark pixels (v < 89.25, i.e. p > 0.65) are rare in this GIMP-saved image: 544 of 344128; the
  // other non-free pixels are 205 (unknown) or mid-grey in between, unknown too.
  EXPECT_GT(occupied_fraction, 0.001);
  EXPECT_LT(occupied_fraction, 0.05);
  EXPECT_GT(c.free, 100 * c.occupied);
}

TEST(RealMaps, GridmapDecomposeExamplePgm) {
  SEMMAP_REQUIRE_SHARED_DATA(dir);
  const MapImage image = read_pgm(dir + "/maps/gridmapdecompose/example.pgm");
  EXPECT_EQ(image.width, 480);
  EXPECT_EQ(image.height, 544);
  EXPECT_EQ(image.maxval, 255);
  EXPECT_EQ(image.samples.size(), 480u * 544u);
  // A map_saver image: only 0, 205 and 254 occur.
  std::array<std::size_t, 256> histogram{};
  for (std::uint16_t v : image.samples) ++histogram[v];
  EXPECT_EQ(histogram[0] + histogram[205] + histogram[254], image.samples.size());
  std::cout << "[ measured ] example.pgm: black " << histogram[0] << ", grey 205 " << histogram[205] << ", 254 "
            << histogram[254] << "\n";
  // Its header says 0.100 m/pix; as a map it reads back like any other.
  MapMetadata md;
  md.resolution_m = 0.1;
  const OccupancyGrid grid = to_occupancy_grid(image, md);
  const CellCounts c = count_cells(grid);
  EXPECT_EQ(c.occupied, histogram[0]);
  EXPECT_EQ(c.free, histogram[254]);
  EXPECT_EQ(c.unknown, histogram[205]);
}

}  // namespace
}  // namespace semmap
