#include "semmap/core/people_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("semmap_people_test_" + name)).string();
}

template <typename Parse>
std::string error_of(Parse parse, const std::string& text) {
  try {
    parse(text, "p.txt");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

std::string thor_error(const std::string& text) {
  return error_of([](const std::string& t, const std::string& n) { parse_thor_csv(t, n); }, text);
}

std::string eth_error(const std::string& text) {
  return error_of([](const std::string& t, const std::string& n) { parse_eth_obsmat(t, n); }, text);
}

void expect_same(const std::vector<PersonObservation>& a, const std::vector<PersonObservation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].stamp_s, b[i].stamp_s);
    EXPECT_EQ(a[i].person_id, b[i].person_id);
    EXPECT_EQ(a[i].x_m, b[i].x_m);
    EXPECT_EQ(a[i].y_m, b[i].y_m);
    EXPECT_EQ(a[i].speed_mps, b[i].speed_mps);
    EXPECT_EQ(a[i].heading_rad, b[i].heading_rad);
  }
}

std::size_t distinct_people(const std::vector<PersonObservation>& observations) {
  std::set<std::int64_t> ids;
  for (const PersonObservation& o : observations) ids.insert(o.person_id);
  return ids.size();
}

// Four lines in the real files' own spelling.
const std::string kThorRows =
    "0.02,12001,-0.046,-3.443,0.141,2.356\n"
    "0.43,12001,-0.077,-3.491,0.1,-1.571\n"
    "244.68,12094,5.111,3.791,1.118,0.18\n"
    "245.08,12094,5.548,3.867,0.949,0.322\n";
const std::string kEthRows =
    "   7.8000000e+02   1.0000000e+00   8.4568443e+00   0.0000000e+00   3.5880664e+00   1.6717144e+00   "
    "0.0000000e+00   1.7629183e-01\r\n"
    "   7.8600000e+02   1.0000000e+00   9.1255301e+00   0.0000000e+00   3.6585832e+00   1.6628772e+00   "
    "0.0000000e+00   3.2672255e-01\r\n"
    "   1.2381000e+04   3.6500000e+02   1.2708071e+01   0.0000000e+00   5.3365408e+00   9.2247497e-01   "
    "0.0000000e+00  -2.3396492e-01\r\n";

TEST(ThorCsv, ParsesRowsWithOrWithoutAHeader) {
  const std::vector<PersonObservation> plain = parse_thor_csv(kThorRows, "t.csv");
  ASSERT_EQ(plain.size(), 4u);
  EXPECT_EQ(plain[1].stamp_s, 0.43);
  EXPECT_EQ(plain[1].person_id, 12001);
  EXPECT_EQ(plain[1].x_m, -0.077);
  EXPECT_EQ(plain[1].y_m, -3.491);
  EXPECT_EQ(plain[1].speed_mps, 0.1);
  EXPECT_EQ(plain[1].heading_rad, -1.571);
  EXPECT_EQ(plain[3].person_id, 12094);

  expect_same(parse_thor_csv("t,id,x,y,speed,heading\n" + kThorRows, "t.csv"), plain);
  // CRLF, blank lines, spaces around fields, no final newline.
  expect_same(parse_thor_csv("\r\n t , id,x,y,speed,heading\r\n0.02, 12001 ,-0.046,-3.443,0.141,2.356\r\n\r\n"
                             "0.43,12001,-0.077,-3.491,0.1,-1.571\r\n244.68,12094,5.111,3.791,1.118,0.18\n"
                             "245.08,12094,5.548,3.867,0.949,0.322",
                             "t.csv"),
              plain);
  EXPECT_TRUE(parse_thor_csv("", "t.csv").empty());
  EXPECT_TRUE(parse_thor_csv("t,id,x,y,speed,heading\n", "t.csv").empty());
}

TEST(ThorCsv, RejectsBadLinesWithFileLineAndReason) {
  EXPECT_EQ(thor_error(kThorRows + "1,2,3,4,5\n"),
            "p.txt:5: expected 6 comma-separated values (t,id,x,y,speed,heading), got 5");
  EXPECT_EQ(thor_error("1,2,3,4,5,6,7\n"), "p.txt:1: expected 6 comma-separated values (t,id,x,y,speed,heading), got 7");
  EXPECT_EQ(thor_error("1,2,3,4,5,\n"), "p.txt:1: heading is not a finite number: ''");
  EXPECT_EQ(thor_error("1,2,3,nan,5,6\n"), "p.txt:1: y is not a finite number: 'nan'");
  EXPECT_EQ(thor_error("1,2,1e309,4,5,6\n"), "p.txt:1: x is not a finite number: '1e309'");
  EXPECT_EQ(thor_error("1,2,3,4,5,6\nt,2,3,4,5,6\n"), "p.txt:2: t is not a finite number: 't'");
  EXPECT_EQ(thor_error("1,2.5,3,4,5,6\n"), "p.txt:1: id is not an integer: '2.5'");
  EXPECT_EQ(thor_error("1,99999999999999999999,3,4,5,6\n"), "p.txt:1: id is not an integer: '99999999999999999999'");
  EXPECT_EQ(thor_error("1,2,3,4,-0.1,6\n"), "p.txt:1: speed is negative: '-0.1'");
  EXPECT_EQ(thor_error("\ntime,id,x,y,speed,heading\n1,2,3,4,5,6\n"),
            "p.txt:2: expected the header 't,id,x,y,speed,heading' or 6 numbers, got 'time,id,x,y,speed,heading'");
  EXPECT_EQ(thor_error("t;id;x;y;speed;heading\n"),
            "p.txt:1: expected the header 't,id,x,y,speed,heading' or 6 numbers, got 't;id;x;y;speed;heading'");
  // A header is allowed once, first.
  EXPECT_EQ(thor_error("1,2,3,4,5,6\nt,id,x,y,speed,heading\n"), "p.txt:2: t is not a finite number: 't'");
  EXPECT_EQ(error_of([](const std::string&, const std::string&) { read_thor_csv(temp_path("absent.csv")); }, ""),
            temp_path("absent.csv") + ": cannot open the file: No such file or directory");
}

TEST(ThorCsv, WriteThenReadIsExact) {
  std::vector<PersonObservation> observations;
  for (int i = 0; i < 20; ++i) {
    PersonObservation o;
    o.stamp_s = 1.7e9 + i / 2.5 + 1e-6;
    o.person_id = i % 3 == 0 ? -7 : 9'000'000'000'000LL + i;
    o.x_m = std::sin(i) * 1e3;
    o.y_m = -1.0 / (i + 1);
    o.speed_mps = i * 0.1;
    o.heading_rad = std::atan2(std::cos(i), -0.5);
    observations.push_back(o);
  }
  const std::string path = temp_path("roundtrip.csv");
  write_thor_csv(path, observations);
  expect_same(read_thor_csv(path), observations);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,id,x,y,speed,heading");

  observations[3].speed_mps = -0.5;
  EXPECT_THROW(write_thor_csv(path, observations), std::invalid_argument);
  observations[3].speed_mps = 0.5;
  observations[4].y_m = NAN;
  EXPECT_THROW(write_thor_csv(path, observations), std::invalid_argument);
  std::filesystem::remove(path);
}

TEST(ThorCsv, CorpusOfTruncationsAndMutationsParsesOrRejects) {
  const std::size_t rejected = testing::expect_parse_or_reject("t,id,x,y,speed,heading\n" + kThorRows, [](const std::string& text) {
    for (const PersonObservation& o : parse_thor_csv(text, "corpus.csv")) {
      ASSERT_TRUE(std::isfinite(o.stamp_s) && std::isfinite(o.x_m) && std::isfinite(o.y_m) &&
                  std::isfinite(o.heading_rad));
      ASSERT_GE(o.speed_mps, 0.0);
    }
  });
  EXPECT_GT(rejected, 100u);
}

TEST(EthObsmat, DerivesStampSpeedAndHeading) {
  const std::vector<PersonObservation> observations = parse_eth_obsmat(kEthRows, "obsmat.txt");
  ASSERT_EQ(observations.size(), 3u);
  const PersonObservation& first = observations[0];
  EXPECT_DOUBLE_EQ(first.stamp_s, 780.0 / 15.0);
  EXPECT_EQ(first.person_id, 1);
  EXPECT_EQ(first.x_m, 8.4568443);
  EXPECT_EQ(first.y_m, 3.5880664);  // the fifth column: the fourth (z) is the vertical
  EXPECT_DOUBLE_EQ(first.speed_mps, std::hypot(1.6717144, 0.17629183));
  EXPECT_DOUBLE_EQ(first.heading_rad, std::atan2(0.17629183, 1.6717144));
  // 6 frames between annotations are 0.4 s (info.txt: annotated at 2.5 fps).
  EXPECT_NEAR(observations[1].stamp_s - first.stamp_s, 0.4, 1e-12);
  EXPECT_EQ(observations[2].person_id, 365);
  EXPECT_LT(observations[2].heading_rad, 0.0);  // vy < 0
  EXPECT_DOUBLE_EQ(parse_eth_obsmat(kEthRows, "obsmat.txt", 25.0)[0].stamp_s, 780.0 / 25.0);
  EXPECT_THROW(parse_eth_obsmat(kEthRows, "obsmat.txt", 0.0), std::invalid_argument);
  EXPECT_THROW(parse_eth_obsmat(kEthRows, "obsmat.txt", NAN), std::invalid_argument);
  EXPECT_TRUE(parse_eth_obsmat("\r\n\n", "obsmat.txt").empty());
}

TEST(EthObsmat, RejectsBadLinesWithFileLineAndReason) {
  EXPECT_EQ(eth_error(kEthRows + "1 2 3 4 5 6 7\n"), "p.txt:4: expected 8 values (frame id x z y vx vz vy), got 7");
  EXPECT_EQ(eth_error("1,2,3,4,5,6,7,8\n"), "p.txt:1: expected 8 values (frame id x z y vx vz vy), got 1");
  EXPECT_EQ(eth_error("1 2 3 4 5 6 7 8 9\n"), "p.txt:1: expected 8 values (frame id x z y vx vz vy), got 9");
  EXPECT_EQ(eth_error("1 2 3 4 5 inf 7 8\n"), "p.txt:1: vx is not a finite number: 'inf'");
  EXPECT_EQ(eth_error("1 2 3 4 y 6 7 8\n"), "p.txt:1: y is not a finite number: 'y'");
  EXPECT_EQ(eth_error("1.5e+00 2 3 4 5 6 7 8\n"), "p.txt:1: frame is not a non-negative integer: '1.5e+00'");
  EXPECT_EQ(eth_error("-6 2 3 4 5 6 7 8\n"), "p.txt:1: frame is not a non-negative integer: '-6'");
  EXPECT_EQ(eth_error("1e300 2 3 4 5 6 7 8\n"), "p.txt:1: frame is not a non-negative integer: '1e300'");
  EXPECT_EQ(eth_error("6 2.5 3 4 5 6 7 8\n"), "p.txt:1: id is not an integer: '2.5'");
  EXPECT_EQ(eth_error("6 2 3 4 5 1.5e308 7 1.5e308\n"),
            "p.txt:1: the speed hypot(vx, vy) or the stamp frame / fps overflows");
}

TEST(EthObsmat, CorpusOfTruncationsAndMutationsParsesOrRejects) {
  const std::size_t rejected = testing::expect_parse_or_reject(kEthRows, [](const std::string& text) {
    for (const PersonObservation& o : parse_eth_obsmat(text, "corpus.txt")) {
      ASSERT_TRUE(std::isfinite(o.stamp_s) && std::isfinite(o.speed_mps) && std::isfinite(o.x_m) &&
                  std::isfinite(o.y_m));
      ASSERT_GE(o.stamp_s, 0.0);
    }
  });
  EXPECT_GT(rejected, 100u);
}

TEST(ThorCsv, RealThor1TracksArePlausible) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::vector<PersonObservation> observations = read_thor_csv(data + "/pedestrians/thor1/tracks.csv");
  // The file has no header; 2180 rows, one contiguous block of rows per track.
  ASSERT_EQ(observations.size(), 2180u);
  EXPECT_EQ(distinct_people(observations), 87u);
  std::map<std::int64_t, double> last_stamp_s;
  int fast = 0, blocks = 0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const PersonObservation& o = observations[i];
    if (i == 0 || o.person_id != observations[i - 1].person_id) ++blocks;
    // Inside the area map.png covers: x in [-11, 12], y in [-10, 13.5] m.
    EXPECT_TRUE(o.x_m >= -11 && o.x_m <= 12 && o.y_m >= -10 && o.y_m <= 13.5) << o.x_m << ", " << o.y_m;
    // Headings are rounded to 3 decimals: 22 rows say 3.142, a hair above pi.
    EXPECT_LE(std::abs(o.heading_rad), kPi + 5e-4);
    if (o.speed_mps >= 5.0) ++fast;
    // Per track, time moves forward at about 2.5 Hz (steps 0.40 to 2.55 s: some samples are missing).
    const auto last = last_stamp_s.find(o.person_id);
    if (last != last_stamp_s.end()) {
      EXPECT_GE(o.stamp_s - last->second, 0.4 - 1e-9);
      EXPECT_LE(o.stamp_s - last->second, 2.6);
    }
    last_stamp_s[o.person_id] = o.stamp_s;
  }
  EXPECT_EQ(blocks, 87);
  EXPECT_EQ(fast, 1);  // a single 8.3 m/s sample, a tracking jump; the next fastest is 4.6 m/s
  EXPECT_NEAR(observations.back().stamp_s, 245.08, 1e-12);
}

TEST(EthObsmat, RealEthSequenceIsPlausible) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::vector<PersonObservation> observations = read_eth_obsmat(data + "/pedestrians/eth/obsmat.txt");
  // CRLF lines, sorted by frame. Ids run 1..367; 19, 32, 102, 158, 165, 225 and 271 are unused.
  ASSERT_EQ(observations.size(), 8908u);
  EXPECT_EQ(distinct_people(observations), 360u);
  std::map<std::int64_t, const PersonObservation*> previous;
  std::vector<double> velocity_error_mps;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const PersonObservation& o = observations[i];
    if (i > 0) {
      EXPECT_GE(o.stamp_s, observations[i - 1].stamp_s);
    }
    EXPECT_LT(o.speed_mps, 4.0);  // the fastest walker: 3.88 m/s
    EXPECT_LE(std::abs(o.heading_rad), kPi);
    const auto p = previous.find(o.person_id);
    if (p != previous.end()) {
      const PersonObservation& a = *p->second;
      // Every annotation of a person follows the last by 6 frames: 0.4 s at 15 fps.
      EXPECT_NEAR(o.stamp_s - a.stamp_s, 0.4, 1e-9);
      const double dt = o.stamp_s - a.stamp_s;
      velocity_error_mps.push_back(std::hypot((o.x_m - a.x_m) / dt - a.speed_mps * std::cos(a.heading_rad),
                                              (o.y_m - a.y_m) / dt - a.speed_mps * std::sin(a.heading_rad)));
    }
    previous[o.person_id] = &o;
  }
  // The file's own velocities agree with the displacements over our 0.4 s steps; with 25 fps (0.24 s)
  // the median disagreement would be ~1 m/s.
  ASSERT_EQ(velocity_error_mps.size(), 8908u - 360u);
  std::nth_element(velocity_error_mps.begin(), velocity_error_mps.begin() + velocity_error_mps.size() / 2,
                   velocity_error_mps.end());
  EXPECT_LT(velocity_error_mps[velocity_error_mps.size() / 2], 0.15);
}

}  // namespace
}  // namespace semmap
