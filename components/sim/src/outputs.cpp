#include "semmap/sim/outputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::sim {
namespace {

namespace fs = std::filesystem;

// Corners of a box's footprint in the map frame.
std::array<Eigen::Vector2d, 4> footprint(const Eigen::Vector2d& center, double half_x, double half_y, double yaw) {
  const Eigen::Vector2d ax(std::cos(yaw), std::sin(yaw)), ay(-std::sin(yaw), std::cos(yaw));
  return {center + ax * half_x + ay * half_y, center - ax * half_x + ay * half_y, center - ax * half_x - ay * half_y,
          center + ax * half_x - ay * half_y};
}

std::ofstream open_or_throw(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  return out;
}

}  // namespace

bool in_layer(const BuiltWorld& world, std::size_t box_index, TrueLayer layer) {
  if (layer == TrueLayer::kAll) return true;
  if (box_index < world.structure_boxes_begin) {
    const bool goods = world.boxes[box_index].label == SurfaceLabel::kPallet;
    return layer == (goods ? TrueLayer::kRackGoods : TrueLayer::kStructure);
  }
  if (layer == TrueLayer::kRackGoods) return false;
  const std::string& kind = world.world.structures.at(box_index - world.structure_boxes_begin).kind;
  if (kind == "pole_like") return false;
  return (kind == "wall") == (layer == TrueLayer::kStructure);
}

OccupancyGrid true_occupancy(const BuiltWorld& world, double resolution_m, double h_min_m, double h_max_m,
                             TrueLayer layer) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const Hall& hall : world.world.halls) {
    lo = lo.cwiseMin(hall.min_m - Eigen::Vector2d::Constant(hall.wall_thickness_m));
    hi = hi.cwiseMax(hall.max_m + Eigen::Vector2d::Constant(hall.wall_thickness_m));
  }
  OccupancyGrid grid;
  grid.resolution_m = resolution_m;
  grid.origin_x_m = lo.x();
  grid.origin_y_m = lo.y();
  grid.width = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution_m));
  grid.height = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution_m));
  grid.cells.assign(static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height), OccupancyGrid::kUnknown);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const Eigen::Vector2d c = grid.cell_centre_m(x, y);
      for (const Hall& hall : world.world.halls) {
        if ((c.array() >= hall.min_m.array()).all() && (c.array() <= hall.max_m.array()).all()) {
          grid.at(x, y) = OccupancyGrid::kFree;
        }
      }
    }
  }
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const Box& box = world.boxes[i];
    const double z0 = box.center_m.z() - box.half_size_m.z(), z1 = box.center_m.z() + box.half_size_m.z();
    if (z1 <= h_min_m || z0 >= h_max_m || !in_layer(world, i, layer)) continue;
    const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
    const double rx = std::abs(c) * box.half_size_m.x() + std::abs(s) * box.half_size_m.y();
    const double ry = std::abs(s) * box.half_size_m.x() + std::abs(c) * box.half_size_m.y();
    const int x0 = std::max(0, static_cast<int>(std::floor((box.center_m.x() - rx - grid.origin_x_m) / resolution_m)));
    const int x1 = std::min(grid.width - 1, static_cast<int>(std::floor((box.center_m.x() + rx - grid.origin_x_m) / resolution_m)));
    const int y0 = std::max(0, static_cast<int>(std::floor((box.center_m.y() - ry - grid.origin_y_m) / resolution_m)));
    const int y1 = std::min(grid.height - 1, static_cast<int>(std::floor((box.center_m.y() + ry - grid.origin_y_m) / resolution_m)));
    // A cell is occupied when the box covers any part of it: test the cell centre against the
    // box grown by half a cell (thin poles still mark their cell).
    const double grow = resolution_m / 2;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d d = grid.cell_centre_m(x, y) - box.center_m.head<2>();
        const double u = c * d.x() + s * d.y(), v = -s * d.x() + c * d.y();
        if (std::abs(u) <= box.half_size_m.x() + grow && std::abs(v) <= box.half_size_m.y() + grow) {
          grid.at(x, y) = OccupancyGrid::kOccupied;
        }
      }
    }
  }
  return grid;
}

void write_ground_truth(const BuiltWorld& world, const std::string& directory) {
  fs::create_directories(directory);
  open_or_throw(directory + "/pick_slots.json") << pick_slots_json(world.pick_slots) << "\n";
  nlohmann::json racks;
  racks["frame"] = "map";
  racks["racks"] = nlohmann::json::array();
  for (const RackBox& r : world.racks) {
    racks["racks"].push_back({{"name", r.name}, {"x", r.center_m.x()}, {"y", r.center_m.y()}, {"yaw", r.yaw_rad},
                              {"length", r.length_m}, {"depth", r.depth_m}, {"height", r.height_m},
                              {"double_sided", r.double_sided}, {"in_production", r.in_production}});
  }
  open_or_throw(directory + "/racks.json") << racks.dump(1) << "\n";
  std::ofstream poles = open_or_throw(directory + "/poles.csv");
  poles << "x,y\n";
  for (const Eigen::Vector2d& p : world.poles_m) poles << p.x() << ',' << p.y() << '\n';
  write_map_server(directory + "/map.yaml", true_occupancy(world));
  write_map_server(directory + "/structure.yaml", true_occupancy(world, 0.05, 0.1, 2.0, TrueLayer::kStructure));
  write_map_server(directory + "/rack_goods.yaml", true_occupancy(world, 0.05, 0.1, 2.0, TrueLayer::kRackGoods));
  write_map_server(directory + "/clutter.yaml", true_occupancy(world, 0.05, 0.1, 2.0, TrueLayer::kClutter));
  nlohmann::json flows;
  flows["frame"] = "map";
  flows["flows"] = nlohmann::json::array();
  for (const PeopleFlow& flow : world.world.people.flows) {
    nlohmann::json path = nlohmann::json::array();
    for (const Eigen::Vector2d& p : flow.path_m) path.push_back({p.x(), p.y()});
    flows["flows"].push_back({{"path_m", path}, {"weight", flow.weight}});
  }
  open_or_throw(directory + "/people_flows.json") << flows.dump(1) << "\n";
  write_world_png(world, directory + "/world.png");
}

void write_world_png(const BuiltWorld& world, const std::string& path, double ppm) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const Hall& hall : world.world.halls) {
    lo = lo.cwiseMin(hall.min_m);
    hi = hi.cwiseMax(hall.max_m);
  }
  const double margin = 2.0;
  const int w = static_cast<int>((hi.x() - lo.x() + 2 * margin) * ppm), h = static_cast<int>((hi.y() - lo.y() + 2 * margin) * ppm);
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(235, 235, 235));
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x() + margin) * ppm)),
                     static_cast<int>(std::lround((hi.y() - p.y() + margin) * ppm)));  // image y points down
  };
  auto fill = [&](const std::array<Eigen::Vector2d, 4>& corners, const cv::Scalar& color, bool filled) {
    std::vector<cv::Point> poly;
    for (const auto& c : corners) poly.push_back(px(c));
    if (filled) {
      cv::fillConvexPoly(image, poly, color, cv::LINE_AA);
    } else {
      cv::polylines(image, poly, true, color, 1, cv::LINE_AA);
    }
  };
  for (const Hall& hall : world.world.halls) {
    cv::rectangle(image, px(hall.min_m), px(hall.max_m), cv::Scalar(255, 255, 255), cv::FILLED);
  }
  for (const Box& box : world.boxes) {
    cv::Scalar color;
    switch (box.label) {
      case SurfaceLabel::kWall: color = cv::Scalar(60, 60, 60); break;
      case SurfaceLabel::kRackPole: continue;  // drawn last, on top
      case SurfaceLabel::kRackBeam: color = cv::Scalar(200, 160, 120); break;
      case SurfaceLabel::kPallet: color = cv::Scalar(150, 200, 230); break;
      case SurfaceLabel::kPoleLike: color = cv::Scalar(40, 40, 200); break;
      default: color = cv::Scalar(120, 120, 200); break;
    }
    fill(footprint(box.center_m.head<2>(), box.half_size_m.x(), box.half_size_m.y(), box.yaw_rad), color, true);
  }
  for (const PickSlot& s : world.pick_slots) {
    const cv::Scalar color = s.in_production ? cv::Scalar(60, 170, 60) : cv::Scalar(0, 140, 255);
    fill(footprint(s.center_m.head<2>(), s.along_m / 2, s.depth_m / 2, s.yaw_rad), color, false);
  }
  for (const RackBox& r : world.racks) {
    fill(footprint(r.center_m, r.length_m / 2, r.depth_m / 2, r.yaw_rad), cv::Scalar(160, 80, 20), false);
    cv::putText(image, r.name, px(r.center_m) + cv::Point(-6, 4), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(160, 80, 20), 1,
                cv::LINE_AA);
  }
  for (const Eigen::Vector2d& p : world.poles_m) cv::circle(image, px(p), std::max(1, static_cast<int>(ppm * 0.06)), cv::Scalar(0, 0, 0), cv::FILLED);
  for (std::size_t i = 1; i < world.world.route_m.size(); ++i) {
    cv::line(image, px(world.world.route_m[i - 1]), px(world.world.route_m[i]), cv::Scalar(200, 0, 200), 2, cv::LINE_AA);
  }
  for (const PeopleFlow& flow : world.world.people.flows) {
    for (std::size_t i = 1; i < flow.path_m.size(); ++i) {
      cv::line(image, px(flow.path_m[i - 1]), px(flow.path_m[i]), cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
    }
  }
  cv::putText(image, world.world.name + ": racks (blue), slots (green; orange = not in production), route (magenta), "
                         "people flows (yellow)",
              cv::Point(5, 14), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the image");
}

namespace {
// The true-pose map cloud: the range and voxel of `semmap map`'s map cloud, so that a detector
// run on both sees the same kind of input and differs only by the poses.
constexpr double kTrueMapMinRangeM = 0.5, kTrueMapMaxRangeM = 60.0, kTrueMapVoxelM = 0.1;
constexpr std::size_t kTrueMapFilterEvery = 50;  // scans between filter passes (bounds memory)
}  // namespace

SimulationRunSummary write_simulation_run(Simulation& simulation, const std::string& directory,
                                          const std::function<void(std::size_t, std::size_t)>& progress) {
  SimulationRunSummary summary;
  fs::create_directories(directory + "/people");
  std::vector<Trajectory> truth, odometry;
  std::vector<PointCloud> true_maps;  // every scan at its true pose, voxel-filtered as it grows
  std::vector<std::size_t> true_map_scans_since_filter;
  std::vector<std::ofstream> places;
  std::ofstream tracks = open_or_throw(directory + "/people/tracks.csv");
  tracks << "t,id,x,y,vx,vy\n";
  std::ofstream detections = open_or_throw(directory + "/people/detections.csv");
  detections << "t,robot_id,x,y,true_positive,person_id\n";
  char line[256];
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    const std::vector<RobotFrame> frames = simulation.step(i);
    const double t = static_cast<double>(Simulation::stamp_ns(i, simulation.period_s())) * 1e-9;
    for (const PersonState& p : simulation.people_at(i)) {
      std::snprintf(line, sizeof(line), "%.3f,%d,%.4f,%.4f,%.4f,%.4f\n", t, p.id, p.position_m.x(), p.position_m.y(),
                    p.velocity_mps.x(), p.velocity_mps.y());
      tracks << line;
    }
    for (const RobotFrame& f : frames) {
      const std::string robot_dir = directory + "/" + f.robot_id;
      if (static_cast<std::size_t>(f.robot) >= truth.size()) {
        fs::create_directories(robot_dir + "/scans");
        truth.resize(static_cast<std::size_t>(f.robot) + 1);
        odometry.resize(static_cast<std::size_t>(f.robot) + 1);
        true_maps.resize(static_cast<std::size_t>(f.robot) + 1);
        true_map_scans_since_filter.resize(static_cast<std::size_t>(f.robot) + 1, 0);
        places.push_back(open_or_throw(robot_dir + "/places.csv"));
        places.back() << "seq,stamp_ns,region,aisle\n";
      }
      char name[32];
      std::snprintf(name, sizeof(name), "/scans/%06llu.pcd", static_cast<unsigned long long>(f.seq));
      write_pcd(robot_dir + name, f.scan);
      truth[static_cast<std::size_t>(f.robot)].push_back({f.stamp_ns, f.T_map_sensor});
      odometry[static_cast<std::size_t>(f.robot)].push_back({f.stamp_ns, f.T_odom_sensor});
      PointCloud& true_map = true_maps[static_cast<std::size_t>(f.robot)];
      append(true_map, transformed(crop_range(f.scan, kTrueMapMinRangeM, kTrueMapMaxRangeM), f.T_map_sensor, "map"));
      if (++true_map_scans_since_filter[static_cast<std::size_t>(f.robot)] == kTrueMapFilterEvery) {
        true_map = voxel_filter(true_map, kTrueMapVoxelM);
        true_map_scans_since_filter[static_cast<std::size_t>(f.robot)] = 0;
      }
      places[static_cast<std::size_t>(f.robot)] << f.seq << ',' << f.stamp_ns << ',' << f.place.region << ','
                                                 << f.place.aisle << '\n';
      for (const Detection& d : f.detections) {
        std::snprintf(line, sizeof(line), "%.3f,%s,%.4f,%.4f,%d,%d\n", t, f.robot_id.c_str(), d.position_m.x(),
                      d.position_m.y(), d.true_positive ? 1 : 0, d.person_id);
        detections << line;
        ++summary.detections;
      }
      ++summary.scans;
      summary.points += f.scan.size();
    }
    ++summary.steps;
    if (progress) progress(i + 1, simulation.step_count());
  }
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (truth[k].empty()) continue;  // robots before first_robot
    const std::string robot_dir = directory + "/robot" + std::to_string(k + 1);
    write_tum(robot_dir + "/poses.tum", truth[k]);
    write_tum(robot_dir + "/odometry.tum", odometry[k]);
    write_pcd(robot_dir + "/true_map.pcd", voxel_filter(true_maps[k], kTrueMapVoxelM));
  }
  return summary;
}

}  // namespace semmap::sim
