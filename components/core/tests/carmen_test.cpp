#include "semmap/core/carmen.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("semmap_carmen_test_" + name)).string();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string error_of(const std::string& text) {
  try {
    parse_carmen(text, "l.log");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

// A FLASER line of n readings 1, 2, .., n with the usual pose and stamp tail.
std::string flaser_line(int n) {
  std::string line = "FLASER " + std::to_string(n);
  for (int i = 1; i <= n; ++i) line += " " + std::to_string(i);
  return line + " 0.1 0.2 0.3 0.1 0.2 0.3 11 pippo 11.01\n";
}

// gzip of (mtime 0):
//   # a tiny CARMEN log
//   PARAM robot_frontlaser_offset 0.0 nohost 0
//   ODOM 1 2 0.5 0.1 0.2 0 10.5 pippo 10.5
//   FLASER 4 1.5 2 2.5 3 0.1 0.2 0.3 0.1 0.2 0.3 11 pippo 11.01
//   NEFF 15
const unsigned char kTinyLogGz[] = {
    0x1f, 0x8b, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x03, 0x55, 0x8b, 0x41, 0x0a, 0xc2, 0x30, 0x14, 0x44,
    0xf7, 0x39, 0xc5, 0x80, 0xfb, 0x90, 0x5f, 0xed, 0x01, 0x82, 0x26, 0x2b, 0xdb, 0x4a, 0x3c, 0x40, 0xa9, 0xd0,
    0x68, 0xa1, 0xe4, 0x97, 0x24, 0x1b, 0x6f, 0xef, 0x57, 0x10, 0x71, 0x31, 0xc3, 0x9b, 0x61, 0x66, 0x87, 0x09,
    0x75, 0x49, 0x4f, 0x1c, 0x6d, 0xe8, 0x5c, 0x8f, 0x95, 0xef, 0xea, 0x62, 0x83, 0xed, 0x90, 0xf9, 0xc6, 0x75,
    0x8c, 0x99, 0x53, 0x5d, 0xa7, 0x32, 0xe7, 0x91, 0x63, 0x2c, 0x73, 0x85, 0xd1, 0x06, 0x89, 0x1f, 0x5c, 0x04,
    0xd5, 0x70, 0x1a, 0x3a, 0x10, 0x1a, 0x69, 0x5b, 0x11, 0x89, 0x84, 0x41, 0xef, 0xb8, 0x2d, 0xdb, 0xc6, 0x1f,
    0x54, 0xfe, 0x6c, 0xaf, 0x2e, 0xe0, 0x00, 0x92, 0xbe, 0x41, 0x23, 0xbe, 0xff, 0xcd, 0xf5, 0x3f, 0x13, 0x7d,
    0xaf, 0xa4, 0x0d, 0xa9, 0xde, 0x79, 0x0f, 0x6a, 0xd5, 0x0b, 0xda, 0x4d, 0xb4, 0xcc, 0xaa, 0x00, 0x00, 0x00};
const std::string kTinyGz(reinterpret_cast<const char*>(kTinyLogGz), sizeof(kTinyLogGz));

void expect_tiny_log(const CarmenLog& log) {
  ASSERT_EQ(log.front_scans.size(), 1u);
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.front_scans[0].ranges_m, (std::vector<float>{1.5f, 2.0f, 2.5f, 3.0f}));
  EXPECT_EQ(log.front_scans[0].logger_stamp_s, 11.01);
  EXPECT_EQ(log.odometry[0].stamp_s, 10.5);
  EXPECT_EQ(log.skipped_messages, (std::map<std::string, std::size_t>{{"NEFF", 1}, {"PARAM", 1}}));
}

LaserScan2D make_scan(std::size_t n, double stamp_s) {
  LaserScan2D scan;
  scan.stamp_s = stamp_s;
  scan.logger_stamp_s = stamp_s + 0.001;
  scan.angle_min_rad = kCarmenFlaserAngleMinRad;
  scan.angle_increment_rad = carmen_flaser_angle_increment_rad(n);
  for (std::size_t i = 0; i < n; ++i) scan.ranges_m.push_back(0.01f * static_cast<float>(i) + 1.0f / 3.0f);
  scan.laser_pose = {1.0 / 3.0, -2.0e-7, 3.1};
  scan.odom_pose = {0.1, 1e6 + 0.123456789, -3.1};
  scan.host = "merci";
  return scan;
}

Odometry2D make_odom(double stamp_s) {
  Odometry2D odom;
  odom.stamp_s = stamp_s;
  odom.logger_stamp_s = stamp_s;
  odom.pose = {stamp_s / 7.0, -1.0, 0.25};
  odom.tv_mps = 0.3;
  odom.rv_radps = -0.1;
  odom.accel_mps2 = 0.05;
  return odom;
}

TEST(Carmen, AnglesFollowCarmensOwnFlaserReader) {
  EXPECT_DOUBLE_EQ(kCarmenFlaserAngleMinRad, -kPi / 2);
  // 180 beams: 1 deg apart, -90 .. +89 deg; 181 beams: -90 .. +90 deg.
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(180), kDeg);
  EXPECT_DOUBLE_EQ(kCarmenFlaserAngleMinRad + 179 * carmen_flaser_angle_increment_rad(180), 89 * kDeg);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(181), kDeg);
  EXPECT_DOUBLE_EQ(kCarmenFlaserAngleMinRad + 180 * carmen_flaser_angle_increment_rad(181), kPi / 2);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(360), 0.5 * kDeg);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(361), 0.5 * kDeg);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(400), 0.25 * kDeg);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(401), 0.25 * kDeg);
  // Any other count: spread over 180 deg, first and last beam at -90 and +90 deg.
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(91), 2 * kDeg);
  EXPECT_DOUBLE_EQ(carmen_flaser_angle_increment_rad(2), kPi);

  const CarmenLog log = parse_carmen(flaser_line(181), "l.log");
  ASSERT_EQ(log.front_scans.size(), 1u);
  EXPECT_EQ(log.front_scans[0].angle_min_rad, kCarmenFlaserAngleMinRad);
  EXPECT_EQ(log.front_scans[0].angle_increment_rad, carmen_flaser_angle_increment_rad(181));
}

TEST(Carmen, ParsesFlaserAndOdomAndCountsOtherKinds) {
  const std::string text =
      "# message formats defined: PARAM SYNC ODOM FLASER RLASER TRUEPOS\n"
      "PARAM robot_frontlaser_offset 0.0 nohost 0\r\n"
      "\n"
      "ODOM 0.5 -1.25 0.785 0.3 -0.1 0.02 1071078718.462310 merci 1071078718.4624\r\n"
      "SYNC whatever\n"
      "RLASER 2 1 1 0 0 0 0 0 0 5 h 5\n"
      "TRUEPOS 1 2 3 4 5 6 7 h 7\n"
      "ROBOTLASER1 0 -1.57 3.14 0.01 80 0.01 0 0 0 0 0 0 0 0 0 0 0 0 0 h 0\n"
      "RAWLASER1 garbage is not checked\n"
      "RAWLASER1 x\n"
      "NEFF 15\n"
      "FLASER  3 1.5\t2.25 0 0.1 0.2 0.3 -0.1 -0.2 -0.3 32.9068 pippo 32.9069";  // no final newline
  const CarmenLog log = parse_carmen(text, "l.log");
  ASSERT_EQ(log.odometry.size(), 1u);
  const Odometry2D& odom = log.odometry[0];
  EXPECT_EQ(odom.pose, Eigen::Vector3d(0.5, -1.25, 0.785));
  EXPECT_EQ(odom.tv_mps, 0.3);
  EXPECT_EQ(odom.rv_radps, -0.1);
  EXPECT_EQ(odom.accel_mps2, 0.02);
  EXPECT_EQ(odom.stamp_s, 1071078718.462310);
  EXPECT_EQ(odom.host, "merci");
  EXPECT_EQ(odom.logger_stamp_s, 1071078718.4624);

  ASSERT_EQ(log.front_scans.size(), 1u);
  const LaserScan2D& scan = log.front_scans[0];
  EXPECT_EQ(scan.ranges_m, (std::vector<float>{1.5f, 2.25f, 0.0f}));
  EXPECT_EQ(scan.laser_pose, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(scan.odom_pose, Eigen::Vector3d(-0.1, -0.2, -0.3));
  EXPECT_EQ(scan.stamp_s, 32.9068);
  EXPECT_EQ(scan.host, "pippo");
  EXPECT_EQ(scan.logger_stamp_s, 32.9069);
  EXPECT_DOUBLE_EQ(scan.angle_increment_rad, kPi / 2);  // 3 beams: -90, 0, +90 deg

  const std::map<std::string, std::size_t> skipped = {{"NEFF", 1},  {"PARAM", 1},       {"RAWLASER1", 2},
                                                      {"RLASER", 1}, {"ROBOTLASER1", 1}, {"SYNC", 1},
                                                      {"TRUEPOS", 1}};
  EXPECT_EQ(log.skipped_messages, skipped);
  EXPECT_TRUE(parse_carmen("", "e.log").front_scans.empty());
}

TEST(Carmen, RejectsMalformedFlaserAndOdomWithFileLineAndReason) {
  const std::string tail = " 0.1 0.2 0.3 0.1 0.2 0.3 11 pippo 11.01\n";
  EXPECT_EQ(error_of("# c\nFLASER 3 1 2" + tail),
            "l.log:2: FLASER: expected 14 fields for 3 readings (FLASER n r_1..r_n x y theta odom_x odom_y "
            "odom_theta ipc_timestamp ipc_hostname logger_timestamp), got 13");
  EXPECT_EQ(error_of("FLASER 3 1 2 3 4" + tail),
            "l.log:1: FLASER: expected 14 fields for 3 readings (FLASER n r_1..r_n x y theta odom_x odom_y "
            "odom_theta ipc_timestamp ipc_hostname logger_timestamp), got 15");
  EXPECT_EQ(error_of("FLASER\n"), "l.log:1: FLASER: missing num_readings");
  EXPECT_EQ(error_of("FLASER x 1 2" + tail), "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: 'x'");
  EXPECT_EQ(error_of("FLASER 10001" + tail),
            "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: '10001'");
  EXPECT_EQ(error_of("FLASER 99999999999999999999" + tail),
            "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: '99999999999999999999'");
  EXPECT_EQ(error_of("FLASER -3 1 2 3" + tail), "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: '-3'");
  EXPECT_EQ(error_of("FLASER 1 1" + tail), "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: '1'");
  EXPECT_EQ(error_of("FLASER 2.0 1 2" + tail), "l.log:1: FLASER: num_readings is not an integer in [2, 10000]: '2.0'");
  EXPECT_EQ(error_of("FLASER 3 1 -0.5 3" + tail), "l.log:1: FLASER: range 2 is negative: '-0.5'");
  EXPECT_EQ(error_of("FLASER 3 1 2 nan" + tail), "l.log:1: FLASER: range 3 is not a finite number: 'nan'");
  EXPECT_EQ(error_of("FLASER 3 inf 2 3" + tail), "l.log:1: FLASER: range 1 is not a finite number: 'inf'");
  EXPECT_EQ(error_of("FLASER 3 1e39 2 3" + tail), "l.log:1: FLASER: range 1 is not a finite number: '1e39'");
  EXPECT_EQ(error_of("FLASER 3 1,5 2 3" + tail), "l.log:1: FLASER: range 1 is not a finite number: '1,5'");
  EXPECT_EQ(error_of("FLASER 3 1 2 3 0.1 0x10 0.3 0.1 0.2 0.3 11 pippo 11.01\n"),
            "l.log:1: FLASER: y is not a finite number: '0x10'");
  EXPECT_EQ(error_of("FLASER 3 1 2 3 0.1 0.2 0.3 0.1 0.2 1e309 11 pippo 11.01\n"),
            "l.log:1: FLASER: odom_theta is not a finite number: '1e309'");
  EXPECT_EQ(error_of("FLASER 3 1 2 3 0.1 0.2 0.3 0.1 0.2 0.3 t pippo 11.01\n"),
            "l.log:1: FLASER: ipc_timestamp is not a finite number: 't'");
  EXPECT_EQ(error_of("FLASER 3 1 2 3 0.1 0.2 0.3 0.1 0.2 0.3 11 pippo -\n"),
            "l.log:1: FLASER: logger_timestamp is not a finite number: '-'");

  EXPECT_EQ(error_of("ODOM 0 0 0 0 0 0 1 pippo\n"),
            "l.log:1: ODOM: expected 10 fields (ODOM x y theta tv rv accel ipc_timestamp ipc_hostname "
            "logger_timestamp), got 9");
  EXPECT_EQ(error_of("ODOM 0 0 0 fast 0 0 1 pippo 1\n"), "l.log:1: ODOM: tv is not a finite number: 'fast'");
  EXPECT_EQ(error_of("\n\nODOM 0 0 -nan 0 0 0 1 pippo 1\n"), "l.log:3: ODOM: theta is not a finite number: '-nan'");
  EXPECT_EQ(error_of("ODOM 0 0 0 0 0 +1 1 pippo 1\n"), "l.log:1: ODOM: accel is not a finite number: '+1'");
}

TEST(Carmen, WriteThenReadIsExact) {
  CarmenLog log;
  log.front_scans = {make_scan(180, 1.5), make_scan(181, 2.5), make_scan(361, 2.5), make_scan(7, 1071078718.462310)};
  log.odometry = {make_odom(1.0), make_odom(2.5), make_odom(2.0), make_odom(1e9 + 0.000001)};  // not sorted
  log.skipped_messages["PARAM"] = 3;  // not written back
  const std::string path = temp_path("roundtrip.log");
  write_carmen(path, log);
  const CarmenLog back = read_carmen(path);
  ASSERT_EQ(back.front_scans.size(), log.front_scans.size());
  for (std::size_t i = 0; i < log.front_scans.size(); ++i) {
    const LaserScan2D& a = log.front_scans[i];
    const LaserScan2D& b = back.front_scans[i];
    EXPECT_EQ(b.stamp_s, a.stamp_s);
    EXPECT_EQ(b.logger_stamp_s, a.logger_stamp_s);
    EXPECT_EQ(b.ranges_m, a.ranges_m);
    EXPECT_EQ(b.angle_min_rad, a.angle_min_rad);
    EXPECT_EQ(b.angle_increment_rad, a.angle_increment_rad);
    EXPECT_EQ(b.laser_pose, a.laser_pose);
    EXPECT_EQ(b.odom_pose, a.odom_pose);
    EXPECT_EQ(b.host, a.host);
  }
  ASSERT_EQ(back.odometry.size(), log.odometry.size());
  for (std::size_t i = 0; i < log.odometry.size(); ++i) {
    const Odometry2D& a = log.odometry[i];
    const Odometry2D& b = back.odometry[i];
    EXPECT_EQ(b.stamp_s, a.stamp_s);
    EXPECT_EQ(b.logger_stamp_s, a.logger_stamp_s);
    EXPECT_EQ(b.pose, a.pose);
    EXPECT_EQ(b.tv_mps, a.tv_mps);
    EXPECT_EQ(b.rv_radps, a.rv_radps);
    EXPECT_EQ(b.accel_mps2, a.accel_mps2);
    EXPECT_EQ(b.host, a.host);
  }
  EXPECT_TRUE(back.skipped_messages.empty());

  // Lines come out merged by stamp: the 1.0 s odometry before the 1.5 s scan.
  std::ifstream in(path);
  std::string comment, first, second;
  std::getline(in, comment);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(comment.rfind("# ", 0), 0u);
  EXPECT_EQ(first.rfind("ODOM 0.14285714285714285 -1 0.25 ", 0), 0u) << first;
  EXPECT_EQ(second.rfind("FLASER 180 0.33333334 ", 0), 0u) << second;
  std::filesystem::remove(path);
}

TEST(Carmen, WriteRefusesWhatFlaserCannotHold) {
  const std::string path = temp_path("refused.log");
  auto write_one = [&](const LaserScan2D& scan) {
    CarmenLog log;
    log.front_scans = {scan};
    write_carmen(path, log);
  };
  LaserScan2D scan = make_scan(180, 1.0);
  EXPECT_NO_THROW(write_one(scan));
  scan.angle_increment_rad = 0.5 * kDeg;  // FLASER 180 means 1 deg
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(180, 1.0);
  scan.angle_min_rad = -kPi / 4;
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(180, 1.0);
  scan.ranges_m[3] = -1.0f;
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(180, 1.0);
  scan.ranges_m[3] = std::nanf("");
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(180, 1.0);
  scan.host = "two words";
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan.host = "";
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(1, 1.0);
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  scan = make_scan(180, 1.0);
  scan.laser_pose.x() = INFINITY;
  EXPECT_THROW(write_one(scan), std::invalid_argument);
  CarmenLog log;
  log.odometry = {make_odom(1.0)};
  log.odometry[0].tv_mps = NAN;
  EXPECT_THROW(write_carmen(path, log), std::invalid_argument);
  std::filesystem::remove(path);
}

TEST(Carmen, ReadsGzipByItsMagicBytes) {
  const std::string path = temp_path("tiny.log");  // no .gz: the content decides
  write_bytes(path, kTinyGz);
  expect_tiny_log(read_carmen(path));

  // Several gzip members, as `cat a.gz b.gz` makes, are one stream.
  write_bytes(path, kTinyGz + kTinyGz);
  const CarmenLog twice = read_carmen(path);
  EXPECT_EQ(twice.front_scans.size(), 2u);
  EXPECT_EQ(twice.odometry.size(), 2u);

  // The same text, plain.
  write_bytes(path, "ODOM 1 2 0.5 0.1 0.2 0 10.5 pippo 10.5\n");
  EXPECT_EQ(read_carmen(path).odometry.size(), 1u);
  std::filesystem::remove(path);
}

TEST(Carmen, CorruptOrTruncatedGzipIsAParseErrorNamingTheFile) {
  const std::string path = temp_path("bad.log.gz");
  auto error = [&](const std::string& bytes) {
    write_bytes(path, bytes);
    try {
      read_carmen(path);
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), 0u);
      return e.reason();
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(kTinyGz.substr(0, 60)), "truncated gzip stream");
  EXPECT_EQ(error(kTinyGz.substr(0, kTinyGz.size() - 1)), "truncated gzip stream");  // inside the length trailer
  EXPECT_EQ(error(kTinyGz.substr(0, 2)), "truncated gzip stream");
  std::string bad_crc = kTinyGz;
  bad_crc[bad_crc.size() - 6] = static_cast<char>(bad_crc[bad_crc.size() - 6] ^ 0x01);
  EXPECT_EQ(error(bad_crc), "corrupt gzip stream: incorrect data check");
  std::string bad_method = kTinyGz;
  bad_method[2] = 0x07;  // compression method 7 does not exist
  EXPECT_EQ(error(bad_method), "corrupt gzip stream: unknown compression method");
  EXPECT_EQ(error(kTinyGz + "trailing text"), "corrupt gzip stream: incorrect header check");
  EXPECT_EQ(error(kTinyGz.substr(0, 2) + std::string(200, 'x')), "corrupt gzip stream: unknown compression method");
  std::filesystem::remove(path);

  try {
    read_carmen(temp_path("does_not_exist.log"));
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.reason(), "cannot open the file: No such file or directory");
  }
}

TEST(Carmen, CorpusOfTruncationsAndMutationsParsesOrRejects) {
  std::string valid =
      "# message formats defined: PARAM SYNC ODOM FLASER RLASER TRUEPOS\n"
      "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "ODOM 0.5 -1.25 0.785 0.3 -0.1 0.02 10.25 pippo 10.25\n";
  valid += flaser_line(12);
  valid += "NEFF 15\nODOM 0.6 -1.2 0.8 0.3 -0.1 0.02 10.5 pippo 10.5\n";
  valid += flaser_line(5);
  const std::size_t rejected = testing::expect_parse_or_reject(valid, [](const std::string& text) {
    const CarmenLog log = parse_carmen(text, "corpus.log");
    for (const LaserScan2D& scan : log.front_scans) {  // what was accepted obeys the contract
      ASSERT_GE(scan.ranges_m.size(), kCarmenMinReadings);
      for (float r : scan.ranges_m) ASSERT_TRUE(std::isfinite(r) && r >= 0.0f);
      ASSERT_TRUE(scan.laser_pose.allFinite() && scan.odom_pose.allFinite() && std::isfinite(scan.stamp_s));
    }
  });
  EXPECT_GT(rejected, 100u);
}

TEST(Carmen, CorpusOfCorruptGzipParsesOrRejects) {
  const std::string path = temp_path("corpus.log.gz");
  const std::size_t rejected = testing::expect_parse_or_reject(
      kTinyGz,
      [&](const std::string& bytes) {
        write_bytes(path, bytes);
        read_carmen(path);
      },
      300);
  EXPECT_GT(rejected, 100u);
  std::filesystem::remove(path);
}

// The four Radish logs in ../shared/data/laser2d, as the folder README describes them.
struct RealLog {
  const char* name;
  std::size_t scans;
  std::size_t readings;  // per FLASER
  std::size_t odometry;
  std::size_t params;
  int backward_stamps;   // FLASER stamps smaller than the one before
};

TEST(Carmen, RealRadishLogsHaveTheDocumentedScans) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  // Scan counts are the README's. The rest was read off the files: intel's FLASER stamps step back
  // 4 times (by up to 0.86 s; the corrected log keeps the original message order), and orebro's
  // FLASER stamps are all 0 (its ODOM stamps are uninitialised memory, e.g. 3.44361e-86).
  const RealLog logs[] = {{"intel", 910, 180, 14541, 2, 4},
                          {"freiburg-079", 4791, 360, 9725, 187, 0},
                          {"orebro", 237, 181, 255, 0, 0},
                          {"aces", 440, 180, 7814, 4, 0}};
  for (const RealLog& expected : logs) {
    SCOPED_TRACE(expected.name);
    const CarmenLog log = read_carmen(data + "/laser2d/" + expected.name + "-corrected.log.gz");
    EXPECT_EQ(log.front_scans.size(), expected.scans);
    EXPECT_EQ(log.odometry.size(), expected.odometry);
    // Besides PARAM only NEFF (one per scan: the corrector's effective particle count, it seems).
    std::map<std::string, std::size_t> skipped = {{"NEFF", expected.scans}};
    if (expected.params > 0) skipped["PARAM"] = expected.params;
    EXPECT_EQ(log.skipped_messages, skipped);

    int backward = 0;
    double max_backward_s = 0.0;
    float min_range_m = 1e9f, max_range_m = 0.0f;
    for (std::size_t i = 0; i < log.front_scans.size(); ++i) {
      const LaserScan2D& scan = log.front_scans[i];
      ASSERT_EQ(scan.ranges_m.size(), expected.readings);
      EXPECT_TRUE(scan.laser_pose.allFinite());
      // In these corrected logs both FLASER poses are the corrected one.
      EXPECT_EQ(scan.laser_pose, scan.odom_pose);
      // theta is not wrapped to [-pi, pi] in these files: it reaches 3.247 rad (intel), -3.186 (freiburg).
      EXPECT_LE(std::abs(scan.laser_pose.z()), kPi + 0.15);
      for (float r : scan.ranges_m) {
        min_range_m = std::min(min_range_m, r);
        max_range_m = std::max(max_range_m, r);
      }
      if (i > 0 && scan.stamp_s < log.front_scans[i - 1].stamp_s) {
        ++backward;
        max_backward_s = std::max(max_backward_s, log.front_scans[i - 1].stamp_s - scan.stamp_s);
      }
    }
    EXPECT_GE(min_range_m, 0.0f);
    EXPECT_LE(max_range_m, 100.0f);
    EXPECT_GT(max_range_m, 30.0f);  // building-sized spaces, in metres (not cm or mm)
    EXPECT_EQ(backward, expected.backward_stamps);
    EXPECT_LT(max_backward_s, 1.0);
    if (std::string(expected.name) == "orebro") {
      for (const LaserScan2D& scan : log.front_scans) EXPECT_EQ(scan.stamp_s, 0.0);
    } else {
      EXPECT_GT(log.front_scans.back().stamp_s - log.front_scans.front().stamp_s, 60.0);
    }
  }
}

}  // namespace
}  // namespace semmap
