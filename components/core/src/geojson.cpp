#include "semmap/core/geojson.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

namespace semmap {
namespace {

// ordered_json keeps "type" first, as GeoJSON is usually read by people too.
using Json = nlohmann::ordered_json;

const char* kind_name(GeoFeature::Kind kind) {
  switch (kind) {
    case GeoFeature::Kind::kPoint:
      return "Point";
    case GeoFeature::Kind::kLineString:
      return "LineString";
    case GeoFeature::Kind::kPolygon:
      return "Polygon";
  }
  return "?";
}

Json position(const Eigen::Vector2d& p_m) { return Json::array({p_m.x(), p_m.y()}); }

Json geometry(const GeoFeature& feature, const std::string& where) {
  const std::vector<Eigen::Vector2d>& points = feature.coordinates_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw std::invalid_argument(where + ": coordinate " + std::to_string(i) + " is not finite");
  }
  Json coordinates = Json::array();
  switch (feature.kind) {
    case GeoFeature::Kind::kPoint:
      if (points.size() != 1) {
        throw std::invalid_argument(where + ": a Point needs exactly 1 coordinate, got " + std::to_string(points.size()));
      }
      coordinates = position(points[0]);
      break;
    case GeoFeature::Kind::kLineString:
      if (points.size() < 2) {
        throw std::invalid_argument(where + ": a LineString needs at least 2 coordinates, got " + std::to_string(points.size()));
      }
      for (const auto& p : points) coordinates.push_back(position(p));
      break;
    case GeoFeature::Kind::kPolygon: {
      std::vector<Eigen::Vector2d> ring = points;
      if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();  // already closed
      std::set<std::pair<double, double>> distinct;
      for (const auto& p : ring) distinct.emplace(p.x(), p.y());
      if (distinct.size() < 3) {
        throw std::invalid_argument(where + ": a Polygon needs at least 3 distinct points, got " + std::to_string(distinct.size()));
      }
      // Shoelace: negative twice-area means clockwise; reverse all but the first corner.
      double twice_area = 0;
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const Eigen::Vector2d& a = ring[i];
        const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
        twice_area += a.x() * b.y() - b.x() * a.y();
      }
      if (twice_area < 0) std::reverse(ring.begin() + 1, ring.end());
      Json exterior = Json::array();
      for (const auto& p : ring) exterior.push_back(position(p));
      exterior.push_back(position(ring.front()));
      coordinates.push_back(std::move(exterior));
      break;
    }
  }
  return Json{{"type", kind_name(feature.kind)}, {"coordinates", std::move(coordinates)}};
}

Json properties(const GeoFeature& feature, const std::string& where) {
  Json out = Json::object();
  for (const auto& [key, value] : feature.properties) {
    if (const double* number = std::get_if<double>(&value)) {
      // JSON has no NaN or infinity (nlohmann would silently write null).
      if (!std::isfinite(*number)) throw std::invalid_argument(where + ": property '" + key + "' is not finite");
      out[key] = *number;
    } else if (const bool* flag = std::get_if<bool>(&value)) {
      out[key] = *flag;
    } else {
      out[key] = std::get<std::string>(value);
    }
  }
  return out;
}

}  // namespace

std::string to_geojson(const std::vector<GeoFeature>& features, const std::string& layer_name) {
  Json collection = {{"type", "FeatureCollection"},
                     {"name", layer_name},
                     {"semmap_frame", "map"},
                     {"semmap_units", "m"},
                     {"features", Json::array()}};
  Json& out = collection["features"];
  for (std::size_t i = 0; i < features.size(); ++i) {
    const std::string where = "layer '" + layer_name + "' feature " + std::to_string(i) + " (" +
                              kind_name(features[i].kind) + ")";
    out.push_back(Json{{"type", "Feature"},
                       {"geometry", geometry(features[i], where)},
                       {"properties", properties(features[i], where)}});
  }
  try {
    return collection.dump(2) + "\n";
  } catch (const nlohmann::json::type_error& e) {  // invalid UTF-8 in a name or value
    throw std::invalid_argument("layer '" + layer_name + "': " + e.what());
  }
}

void write_geojson(const std::string& path, const std::vector<GeoFeature>& features, const std::string& layer_name) {
  const std::string text = to_geojson(features, layer_name);  // validate before touching the file
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << text;
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
