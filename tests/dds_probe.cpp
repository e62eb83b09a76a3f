// semmap_dds_probe: one DDS participant that writes or reads the fleet's occupancy map topic, for
// the security test (tests/security_test.cpp) to start as a real process. Its participant comes from
// the `dds:` section of a YAML file, read by the same code as the launcher's, security block included.
//
//   semmap_dds_probe --config dds.yaml --role write --robot-id fleet     writes a grid every --period-ms
//   semmap_dds_probe --config dds.yaml --role read                       prints every grid it receives
//
// stdout, one line per event, flushed: "READY", "MATCHED n" (matched remote endpoints changed),
// "WROTE version", "RECEIVED robot_id version cells". A writer or reader that the security plugins
// refuse prints "REFUSED: why" and exits 3; a bad config exits 2. Runs until SIGTERM / SIGINT.
#include <semmap/msg/OccupancyGridPubSubTypes.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>

#include "semmap/core/config.hpp"
#include "semmap/runtime/dds_config.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/topics.hpp"
#include "semmap/runtime/writer.hpp"

namespace {

using GridType = semmap::msg::OccupancyGridPubSubType;
std::atomic<bool> g_stop{false};
std::mutex g_print_mutex;

void print_line(const std::string& line) {
  std::lock_guard<std::mutex> lock(g_print_mutex);
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semmap_dds_probe: write or read semmap/occupancy through semmap's runtime (security test)"};
  std::string config_path, role, robot_id = "probe";
  std::string topic = semmap::runtime::topics::kOccupancy.name;
  int period_ms = 100;
  int side_cells = 100;
  app.add_option("--config", config_path, "YAML with a dds: section")->required();
  app.add_option("--role", role, "write or read")->required()->check(CLI::IsMember({"write", "read"}));
  app.add_option("--robot-id", robot_id, "robot_id of the written grids");
  app.add_option("--topic", topic, "topic (map QoS)");
  app.add_option("--period-ms", period_ms, "ms between writes")->check(CLI::PositiveNumber);
  app.add_option("--side-cells", side_cells, "grid width = height in cells")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  semmap::runtime::DdsSettings settings;
  try {
    const auto root = semmap::config::Node::load_file(config_path);
    if (auto dds = root.optional_child("dds")) settings = semmap::runtime::read_dds_settings(*dds);
    root.check_all_keys_used();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semmap_dds_probe: %s\n", e.what());
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });

  const semmap::runtime::TopicSpec spec{topic, "map"};
  try {
    auto participant = std::make_shared<semmap::runtime::Participant>(settings, "semmap_dds_probe_" + role);
    if (role == "write") {
      semmap::runtime::Writer<GridType> writer(participant, spec);
      print_line("READY");
      semmap::msg::OccupancyGrid grid;
      grid.robot_id(robot_id);
      grid.resolution_m(0.05);
      grid.origin().orientation().w(1.0);  // a unit quaternion: readers drop a zero one
      grid.width(static_cast<std::uint32_t>(side_cells));
      grid.height(static_cast<std::uint32_t>(side_cells));
      grid.cells().assign(static_cast<std::size_t>(side_cells) * side_cells, 255);
      int matched = 0;
      for (std::uint64_t version = 1; !g_stop; ++version) {
        grid.version(version);
        if (writer.write(grid)) print_line("WROTE " + std::to_string(version));
        if (writer.matched_readers() != matched) {
          matched = writer.matched_readers();
          print_line("MATCHED " + std::to_string(matched));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
      }
    } else {
      semmap::runtime::Reader<GridType> reader(participant, spec, [](const semmap::msg::OccupancyGrid& g) {
        print_line("RECEIVED " + g.robot_id() + " " + std::to_string(g.version()) + " " +
                   std::to_string(g.cells().size()));
      });
      print_line("READY");
      int matched = 0;
      while (!g_stop) {
        if (reader.matched_writers() != matched) {
          matched = reader.matched_writers();
          print_line("MATCHED " + std::to_string(matched));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  } catch (const semmap::runtime::DdsError& e) {
    print_line(std::string("REFUSED: ") + e.what());
    return 3;
  }
  return 0;
}
