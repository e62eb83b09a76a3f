#include "semmap/core/geojson.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace semmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

GeoFeature feature(GeoFeature::Kind kind, std::vector<Eigen::Vector2d> points) {
  GeoFeature f;
  f.kind = kind;
  f.coordinates_m = std::move(points);
  return f;
}

json position(double x, double y) { return json::array({x, y}); }

std::string invalid_argument_of(const std::vector<GeoFeature>& features) {
  try {
    to_geojson(features, "layer");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(GeoJson, WritesAFeatureCollectionInTheMapFrame) {
  GeoFeature slot = feature(GeoFeature::Kind::kPoint, {{12.25, -3.5}});
  slot.properties["label"] = std::string("slot A-12");
  slot.properties["confidence"] = 0.875;
  slot.properties["verified"] = true;
  GeoFeature aisle = feature(GeoFeature::Kind::kLineString, {{0, 0}, {10, 0.1}, {20, -1e-9}});
  aisle.properties["width_m"] = 3.2;
  GeoFeature rack = feature(GeoFeature::Kind::kPolygon, {{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  rack.properties["kind"] = std::string("rack");
  rack.properties["blocked"] = false;

  const json doc = json::parse(to_geojson({slot, aisle, rack}, "warehouse_semantics"));
  EXPECT_EQ(doc.at("type"), "FeatureCollection");
  EXPECT_EQ(doc.at("name"), "warehouse_semantics");
  EXPECT_EQ(doc.at("semmap_frame"), "map");
  EXPECT_EQ(doc.at("semmap_units"), "m");
  EXPECT_EQ(doc.size(), 5u);  // nothing else at the top level
  const json& features = doc.at("features");
  ASSERT_EQ(features.size(), 3u);
  for (const json& f : features) {
    EXPECT_EQ(f.at("type"), "Feature");
    EXPECT_EQ(f.size(), 3u);  // type, geometry, properties
  }

  EXPECT_EQ(features[0].at("geometry"), (json{{"type", "Point"}, {"coordinates", position(12.25, -3.5)}}));
  EXPECT_EQ(features[0].at("properties"), (json{{"label", "slot A-12"}, {"confidence", 0.875}, {"verified", true}}));
  EXPECT_TRUE(features[0].at("properties").at("confidence").is_number_float());
  EXPECT_TRUE(features[0].at("properties").at("verified").is_boolean());

  EXPECT_EQ(features[1].at("geometry").at("type"), "LineString");
  EXPECT_EQ(features[1].at("geometry").at("coordinates"),
            (json::array({position(0, 0), position(10, 0.1), position(20, -1e-9)})));
  EXPECT_EQ(features[1].at("properties"), (json{{"width_m", 3.2}}));

  EXPECT_EQ(features[2].at("geometry").at("type"), "Polygon");
  EXPECT_EQ(features[2].at("geometry").at("coordinates"),
            (json::array({json::array({position(0, 0), position(2, 0), position(2, 1), position(0, 1), position(0, 0)})})));
  EXPECT_EQ(features[2].at("properties"), (json{{"kind", "rack"}, {"blocked", false}}));
}

TEST(GeoJson, EmptyLayerAndEmptyProperties) {
  const json doc = json::parse(to_geojson({}, "empty"));
  EXPECT_TRUE(doc.at("features").is_array());
  EXPECT_TRUE(doc.at("features").empty());
  const json one = json::parse(to_geojson({feature(GeoFeature::Kind::kPoint, {{1, 2}})}, "p"));
  EXPECT_TRUE(one.at("features")[0].at("properties").is_object());
  EXPECT_TRUE(one.at("features")[0].at("properties").empty());
}

TEST(GeoJson, PolygonsAreClosedOnceAndCounterClockwise) {
  auto ring_of = [](const GeoFeature& f) {
    return json::parse(to_geojson({f}, "l")).at("features")[0].at("geometry").at("coordinates").at(0);
  };
  const json expected = json::array({position(0, 0), position(4, 0), position(4, 3), position(0, 0)});
  EXPECT_EQ(ring_of(feature(GeoFeature::Kind::kPolygon, {{0, 0}, {4, 0}, {4, 3}})), expected);
  // Already closed by the caller: not closed a second time.
  EXPECT_EQ(ring_of(feature(GeoFeature::Kind::kPolygon, {{0, 0}, {4, 0}, {4, 3}, {0, 0}})), expected);
  // Clockwise input is reversed (RFC 7946 right-hand rule), keeping the first corner first.
  EXPECT_EQ(ring_of(feature(GeoFeature::Kind::kPolygon, {{0, 0}, {4, 3}, {4, 0}})), expected);
  EXPECT_EQ(ring_of(feature(GeoFeature::Kind::kPolygon, {{0, 0}, {4, 3}, {4, 0}, {0, 0}})), expected);
}

TEST(GeoJson, RejectsDegenerateGeometryNamingTheFeature) {
  using Kind = GeoFeature::Kind;
  const GeoFeature ok = feature(Kind::kPoint, {{0, 0}});
  EXPECT_EQ(invalid_argument_of({ok, feature(Kind::kPoint, {})}),
            "layer 'layer' feature 1 (Point): a Point needs exactly 1 coordinate, got 0");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPoint, {{0, 0}, {1, 1}})}),
            "layer 'layer' feature 0 (Point): a Point needs exactly 1 coordinate, got 2");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kLineString, {{0, 0}})}),
            "layer 'layer' feature 0 (LineString): a LineString needs at least 2 coordinates, got 1");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPolygon, {{0, 0}, {1, 0}})}),
            "layer 'layer' feature 0 (Polygon): a Polygon needs at least 3 distinct points, got 2");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPolygon, {{0, 0}, {1, 0}, {1, 0}, {0, 0}})}),
            "layer 'layer' feature 0 (Polygon): a Polygon needs at least 3 distinct points, got 2");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPolygon, {})}),
            "layer 'layer' feature 0 (Polygon): a Polygon needs at least 3 distinct points, got 0");
}

TEST(GeoJson, RejectsNonFiniteNumbersAndInvalidUtf8) {
  using Kind = GeoFeature::Kind;
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPoint, {{NAN, 0}})}),
            "layer 'layer' feature 0 (Point): coordinate 0 is not finite");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kLineString, {{0, 0}, {1, INFINITY}})}),
            "layer 'layer' feature 0 (LineString): coordinate 1 is not finite");
  EXPECT_EQ(invalid_argument_of({feature(Kind::kPolygon, {{0, 0}, {1, 0}, {NAN, NAN}})}),
            "layer 'layer' feature 0 (Polygon): coordinate 2 is not finite");
  GeoFeature bad_property = feature(Kind::kPoint, {{0, 0}});
  bad_property.properties["height_m"] = std::nan("");
  EXPECT_EQ(invalid_argument_of({bad_property}), "layer 'layer' feature 0 (Point): property 'height_m' is not finite");
  GeoFeature bad_text = feature(Kind::kPoint, {{0, 0}});
  bad_text.properties["label"] = std::string("\xff\xfe");
  EXPECT_NE(invalid_argument_of({bad_text}).find("UTF-8"), std::string::npos) << invalid_argument_of({bad_text});
}

TEST(GeoJson, StringsAndNumbersRoundTripExactly) {
  GeoFeature f = feature(GeoFeature::Kind::kLineString, {});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> metres(-1e4, 1e4);
  for (int i = 0; i < 200; ++i) f.coordinates_m.emplace_back(metres(rng), metres(rng) * 1e-6);
  f.coordinates_m.emplace_back(0.1, 1e-300);
  f.coordinates_m.emplace_back(-0.0, 5e-324);  // denormal
  f.properties["text"] = std::string("Gång 3 \"north\"\n\ttab \\ slash");
  f.properties["tiny"] = 1.0000000000000002;
  f.properties["big"] = 1.7976931348623157e308;
  const json doc = json::parse(to_geojson({f}, "lagerplats \"x\""));
  EXPECT_EQ(doc.at("name"), "lagerplats \"x\"");
  const json& coords = doc.at("features")[0].at("geometry").at("coordinates");
  ASSERT_EQ(coords.size(), f.coordinates_m.size());
  for (std::size_t i = 0; i < coords.size(); ++i) {
    EXPECT_EQ(coords[i][0].get<double>(), f.coordinates_m[i].x()) << i;
    EXPECT_EQ(coords[i][1].get<double>(), f.coordinates_m[i].y()) << i;
  }
  const json& props = doc.at("features")[0].at("properties");
  EXPECT_EQ(props.at("text"), "Gång 3 \"north\"\n\ttab \\ slash");
  EXPECT_EQ(props.at("tiny").get<double>(), 1.0000000000000002);
  EXPECT_EQ(props.at("big").get<double>(), 1.7976931348623157e308);
}

TEST(GeoJson, StringLiteralPropertyIsAString) {
  // C++20 variant conversion picks std::string for a literal (not bool, as C++17 did).
  const GeoProperty p = "rack";
  EXPECT_TRUE(std::holds_alternative<std::string>(p));
}

TEST(GeoJson, WritesTheFileOrNothing) {
  const fs::path dir = fs::temp_directory_path() / "semmap_geojson_test";
  fs::create_directories(dir);
  const std::string path = (dir / "layer.geojson").string();
  fs::remove(path);
  const std::vector<GeoFeature> features = {feature(GeoFeature::Kind::kPoint, {{1.5, 2.5}})};
  write_geojson(path, features, "pois");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), to_geojson(features, "pois"));
  EXPECT_EQ(json::parse(text.str()).at("features")[0].at("geometry").at("coordinates"), position(1.5, 2.5));

  const std::string bad_path = (dir / "bad.geojson").string();
  fs::remove(bad_path);
  EXPECT_THROW(write_geojson(bad_path, {feature(GeoFeature::Kind::kPoint, {})}, "x"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(bad_path));  // validated before the file is created
  EXPECT_THROW(write_geojson((dir / "no" / "such.geojson").string(), features, "x"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap
