#pragma once
// GeoJSON (RFC 7946) output of semantic map layers: one FeatureCollection per layer, with
// Point, LineString and Polygon features and flat string / number / bool properties.
//
// Coordinates are in the MAP frame, in metres (x, y), NOT WGS84 longitude / latitude: GIS tools
// must be told so (no CRS is implied). The collection says so itself with the foreign members
// "semmap_frame": "map" and "semmap_units": "m", and names the layer in "name".
//
// Output shape:
//   {"type": "FeatureCollection", "name": <layer>, "semmap_frame": "map", "semmap_units": "m",
//    "features": [{"type": "Feature", "geometry": {"type": "Point", "coordinates": [x, y]},
//                  "properties": {...}}, ...]}
// Point: [x, y]; LineString: [[x, y], ...]; Polygon: [[[x, y], ..., first point again]] (one
// exterior ring, no holes). Numbers are written so that they parse back to the same double.

#include <map>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace semmap {

// Note: write integers as doubles (3.0); a string literal selects std::string.
using GeoProperty = std::variant<std::string, double, bool>;

struct GeoFeature {
  enum class Kind { kPoint, kLineString, kPolygon };
  Kind kind = Kind::kPoint;
  // Point: exactly 1; LineString: >= 2; Polygon: the ring's corners, >= 3 distinct, closed on
  // output (the first point is repeated unless it already is last). Rings are written
  // counter-clockwise (RFC 7946's right-hand rule): a clockwise ring is reversed.
  std::vector<Eigen::Vector2d> coordinates_m;  // map frame
  std::map<std::string, GeoProperty> properties;
};

// Throws std::invalid_argument naming the feature for a wrong point count, a non-finite
// coordinate or number property, or a string that is not valid UTF-8.
std::string to_geojson(const std::vector<GeoFeature>& features, const std::string& layer_name);

// As to_geojson, into a file; throws std::runtime_error naming the file when it cannot be written.
void write_geojson(const std::string& path, const std::vector<GeoFeature>& features, const std::string& layer_name);

}  // namespace semmap
