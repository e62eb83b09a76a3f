#include "semmap/storage/storage_output.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "semmap/core/geojson.hpp"
#include "semmap/core/map_server.hpp"

namespace semmap::storage {

std::string storage_json(const StorageResult& result, const StorageOptions& options) {
  nlohmann::ordered_json out;
  out["frame"] = "map";
  out["units"] = {{"length", "m"}, {"area", "m2"}};
  out["used_flow"] = result.used_flow;
  out["options"] = {{"pallet_length_m", options.pallet_length_m}, {"pallet_width_m", options.pallet_width_m},
                    {"clearance_m", options.clearance_m},         {"busy_share", options.busy_share},
                    {"slot_access_m", options.slot_access_m},     {"min_region_area_m2", options.min_region_area_m2}};
  out["busy_intensity_threshold"] = result.busy_intensity_threshold;
  out["traversable_area_m2"] = result.traversable_area_m2;
  out["busy_area_m2"] = result.busy_area_m2;
  out["storage_area_m2"] = result.storage_area_m2;
  out["notes"] = result.notes;
  out["regions"] = nlohmann::ordered_json::array();
  for (const StorageRegion& region : result.regions) {
    nlohmann::ordered_json polygon = nlohmann::ordered_json::array();
    for (const Eigen::Vector2d& p : region.polygon_m) polygon.push_back({p.x(), p.y()});
    out["regions"].push_back({{"id", region.id},
                              {"area_m2", region.area_m2},
                              {"centroid", {region.centroid_m.x(), region.centroid_m.y()}},
                              {"polygon", polygon}});
  }
  out["busy_locations"] = nlohmann::ordered_json::array();
  for (const Eigen::Vector2d& p : result.busy_locations_m) out["busy_locations"].push_back({p.x(), p.y()});
  return out.dump(1);
}

void write_storage(const std::string& directory, const StorageResult& result, const StorageOptions& options) {
  std::filesystem::create_directories(directory);
  {
    const std::string path = directory + "/storage.json";
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << storage_json(result, options) << "\n";
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  std::vector<GeoFeature> features;
  for (const StorageRegion& region : result.regions) {
    if (region.polygon_m.size() < 3) continue;  // a region one cell wide has no ring; the mask has it
    GeoFeature f;
    f.kind = GeoFeature::Kind::kPolygon;
    f.coordinates_m = region.polygon_m;
    f.properties = {{"kind", std::string("storage")}, {"id", static_cast<double>(region.id)}, {"area_m2", region.area_m2}};
    features.push_back(std::move(f));
  }
  for (const Eigen::Vector2d& p : result.busy_locations_m) {
    GeoFeature f;
    f.kind = GeoFeature::Kind::kPoint;
    f.coordinates_m = {p};
    f.properties = {{"kind", std::string("busy")}};
    features.push_back(std::move(f));
  }
  write_geojson(directory + "/storage.geojson", features, "storage");
  OccupancyGrid mask = result.grid;
  mask.cells.assign(result.storage.size(), OccupancyGrid::kFree);
  for (std::size_t i = 0; i < result.storage.size(); ++i) {
    if (result.storage[i]) mask.cells[i] = OccupancyGrid::kOccupied;
  }
  if (mask.width > 0 && mask.height > 0) write_map_server(directory + "/storage_mask.yaml", mask);
}

}  // namespace semmap::storage
