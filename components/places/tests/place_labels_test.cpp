#include "semmap/places/place_labels.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "semmap/core/io_error.hpp"

namespace semmap::places {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << text;
  return path.string();
}

TEST(PlaceLabels, ReadsColumnsBySeqWhateverTheLineEndings) {
  const PlaceLabels l = read_place_labels(write_temp("labels_ok", "seq,stamp_ns,region,aisle\r\n0,5,hall_a,in_aisle\r\n\r\n7,9,hall_b,border\r\n"));
  EXPECT_EQ(l.columns, (std::vector<std::string>{"region", "aisle"}));
  ASSERT_EQ(l.by_seq.size(), 2u);
  EXPECT_EQ(l.by_seq.at(7).at("aisle"), "border");
  EXPECT_EQ(l.by_seq.at(0).at("region"), "hall_a");
}

TEST(PlaceLabels, BadFilesNameTheLine) {
  const auto message = [](const std::string& text) {
    try {
      read_place_labels(write_temp("labels_bad", text));
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("").find(":1: empty"), std::string::npos);
  EXPECT_NE(message("stamp_ns,aisle\n1,in\n").find(":1: the header has no \"seq\" column"), std::string::npos);
  EXPECT_NE(message("seq,aisle,aisle\n").find(":1: column \"aisle\" appears twice"), std::string::npos);
  EXPECT_NE(message("seq,,aisle\n").find(":1: column 2 has no name"), std::string::npos);
  EXPECT_NE(message("seq,aisle\n1x,in\n").find(":2: seq \"1x\" is not a whole number"), std::string::npos);
  EXPECT_NE(message("seq,aisle\n0,in,out\n").find(":2: 3 fields, the header has 2"), std::string::npos);
  EXPECT_NE(message("seq,aisle\n0,\n").find(":2: aisle is empty"), std::string::npos);
  EXPECT_NE(message("seq,aisle\n0,in\n0,out\n").find(":3: seq 0 appears twice"), std::string::npos);
}

TEST(PlaceLabels, AgreementIsScoredAtTheLabelsCount) {
  // Three tight groups far apart: the tree's 3-category cut is the labels exactly.
  std::vector<Eigen::VectorXd> d;
  std::vector<int> truth;
  for (int g = 0; g < 3; ++g) {
    for (int i = 0; i < 4; ++i) {
      d.push_back(Eigen::Vector2d(10.0 * g * g + 0.01 * i, 0.0));
      truth.push_back(g);
    }
  }
  const PlaceCategories tree = categorise_places(d, 1e-9);
  const std::optional<LabelAgreement> a = agreement_at_label_count(tree, truth);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->labels, 3);
  EXPECT_EQ(a->categories, 3);
  EXPECT_DOUBLE_EQ(a->ari, 1.0);
  // A tree with fewer categories than labels cannot be scored at their count.
  EXPECT_FALSE(agreement_at_label_count(categorise_places(d, 1e3), truth));
}

}  // namespace
}  // namespace semmap::places
