// semmap register: D2D-NDT registration of one point cloud to another (semmap::register_d2d),
// with the preprocessing of bench/registration_bench.cpp (a 0.2 m centroid voxel filter on both
// clouds, as pcl::VoxelGrid does it) and the default RegistrationOptions.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/registration/d2d_registration.hpp"
#include "cloud_input.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct RegisterArgs {
  std::string source;
  std::string target;
  std::vector<double> init;  // x y z (m) roll pitch yaw (deg)
  double voxel_m = 0.2;
  std::vector<double> resolutions;
  bool json = false;
};

std::size_t finite_count(const PointCloud& cloud) {
  return static_cast<std::size_t>(
      std::count_if(cloud.points.begin(), cloud.points.end(), [](const Eigen::Vector3f& p) { return p.allFinite(); }));
}

Eigen::Isometry3d initial_guess(const std::vector<double>& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (v.empty()) return T;
  const double deg = kPi / 180.0;
  T.linear() = (Eigen::AngleAxisd(v[5] * deg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4] * deg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3] * deg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

int run_register(const RegisterArgs& args) {
  const char* const me = "semmap register: ";
  if (!args.init.empty()) {
    if (args.init.size() != 6) {
      std::cerr << me << "--init needs 6 values: x y z (m) roll pitch yaw (deg)\n";
      return 2;
    }
    for (double x : args.init) {
      if (!std::isfinite(x)) {
        std::cerr << me << "--init values must be finite\n";
        return 2;
      }
    }
  }
  if (!std::isfinite(args.voxel_m) || args.voxel_m < 0.0) {
    std::cerr << me << "--voxel must be >= 0 m (0 = off), got " << args.voxel_m << "\n";
    return 2;
  }
  RegistrationOptions options;
  if (!args.resolutions.empty()) options.resolutions_m = args.resolutions;
  if (auto e = options.Validate()) {
    std::cerr << me << (e->field == "resolutions_m" ? std::string("--resolutions") : "RegistrationOptions." + e->field)
              << ": " << e->rule << "\n";
    return 2;
  }

  PointCloud clouds[2];
  const std::string* paths[2] = {&args.source, &args.target};
  const char* roles[2] = {"source", "target"};
  for (int c = 0; c < 2; ++c) {
    const std::string& path = *paths[c];
    try {
      if (!read_cloud(path, clouds[c])) {
        std::cerr << me << path << ": unknown point cloud kind (expected .pcd or .ply)\n";
        return 2;
      }
    } catch (const ParseError& e) {
      std::cerr << me << e.what() << "\n";
      return 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << me << path << ": " << e.what() << "\n";
      return 2;
    }
    if (clouds[c].empty()) {
      std::cerr << me << path << ": the " << roles[c] << " cloud has no points\n";
      return 2;
    }
    if (finite_count(clouds[c]) == 0) {
      std::cerr << me << path << ": the " << roles[c] << " cloud has no finite points (" << clouds[c].size()
                << " points, all NaN or infinite)\n";
      return 2;
    }
    if (args.voxel_m > 0.0) clouds[c] = voxel_filter(clouds[c], args.voxel_m);
  }

  const Eigen::Isometry3d init = initial_guess(args.init);
  RegistrationResult r;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    r = register_d2d(clouds[0], clouds[1], init, options);
  } catch (const std::invalid_argument& e) {
    std::cerr << me << args.source << " -> " << args.target << ": " << e.what() << "\n";
    return 2;
  }
  const double time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  const Eigen::Matrix4d M = r.T_target_source.matrix();
  if (args.json) {
    nlohmann::ordered_json j;
    j["T_target_source"] = nlohmann::ordered_json::array();
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) j["T_target_source"].push_back(M(row, col));
    j["converged"] = r.converged;
    j["iterations"] = r.iterations;
    j["score"] = r.score;
    j["time_ms"] = time_ms;
    std::cout << j.dump() << "\n";  // nlohmann prints doubles with the shortest round-trip form
    if (!r.converged) std::cerr << me << "not converged: " << r.message << "\n";
    return 0;
  }
  std::cout << "T_target_source (" << args.source << " -> " << args.target << "; " << clouds[0].size() << " / "
            << clouds[1].size() << " points";
  if (args.voxel_m > 0.0) std::cout << " after a " << args.voxel_m << " m voxel filter";
  std::cout << "):\n";
  std::cout << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (int row = 0; row < 4; ++row) {
    std::cout << " ";
    for (int col = 0; col < 4; ++col) std::cout << " " << M(row, col);
    std::cout << "\n";
  }
  std::cout << "converged " << (r.converged ? "yes" : "no") << ", " << r.iterations << " iterations, score " << r.score
            << std::setprecision(6) << ", " << time_ms << " ms\n";
  std::cout << "translation " << r.T_target_source.translation().norm() << " m, rotation "
            << Eigen::AngleAxisd(r.T_target_source.linear()).angle() * 180.0 / kPi << " deg\n";
  if (!r.message.empty()) std::cout << "stopped: " << r.message << "\n";
  return 0;
}

}  // namespace

Tool add_register(CLI::App& app) {
  auto* command = app.add_subcommand(
      "register",
      "register SOURCE to TARGET with semmap's D2D-NDT (default options, coarse to fine); prints T_target_source");
  auto args = std::make_shared<RegisterArgs>();
  command->add_option("source", args->source, "source cloud (.pcd or .ply)")->required();
  command->add_option("target", args->target, "target cloud (.pcd or .ply)")->required();
  command
      ->add_option("--init", args->init,
                   "initial guess of T_target_source: x y z in metres, roll pitch yaw in DEGREES, "
                   "R = Rz(yaw) Ry(pitch) Rx(roll) (default: identity)")
      ->expected(6);
  command->add_option("--voxel", args->voxel_m,
                      "edge in metres of the centroid voxel filter applied to both clouds first (0 = off)")
      ->capture_default_str();
  command
      ->add_option("--resolutions", args->resolutions,
                   "NDT cell sizes in metres, coarse to fine, comma-separated (default 2,1,0.5)")
      ->delimiter(',')
      ->allow_extra_args(false);  // one comma-separated word, so positionals may follow
  command->add_flag("--json", args->json,
                    "print one JSON object: T_target_source (16 numbers, row-major), converged, iterations, score, "
                    "time_ms");
  return {command, [=] { return run_register(*args); }};
}

}  // namespace semmap::tools
