// Several hosts on this machine: each robot and the fleet server in a network namespace of its own
// (scripts/netns_hosts.sh: one address each on 10.231.0.0/24, joined by a bridge, nothing else)
// and with a /dev/shm of its own, so DDS between them can only be UDP between those addresses —
// as between real hosts. semmap's opt-in semmap_network profile with dds.interfaces and dds.peers.
// Needs root (network namespaces); skipped with a message otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "process_harness.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kScript = std::string(SEMMAP_SOURCE_DIR) + "/scripts/netns_hosts.sh";

// Output of a shell command, and whether it succeeded.
struct CommandResult {
  bool ok = false;
  std::string out;
};

CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.out += buffer;
  result.ok = pclose(pipe) == 0;
  return result;
}

// The namespaces of one test, removed on destruction.
class SimulatedHosts {
 public:
  SimulatedHosts(std::string tag, std::vector<std::string> hosts) : tag_(std::move(tag)), hosts_(std::move(hosts)) {
    std::string command = kScript + " up " + tag_;
    for (const std::string& host : hosts_) command += " " + host;
    const CommandResult up = run_command(command);
    error_ = up.ok ? "" : up.out;
    std::istringstream lines(up.out);
    std::string host, address, ns;
    while (lines >> host >> address >> ns) address_[host] = address;
  }
  ~SimulatedHosts() {
    std::string command = kScript + " down " + tag_;
    for (const std::string& host : hosts_) command += " " + host;
    run_command(command);
  }
  SimulatedHosts(const SimulatedHosts&) = delete;
  SimulatedHosts& operator=(const SimulatedHosts&) = delete;

  const std::string& error() const { return error_; }
  std::string address(const std::string& host) const { return address_.at(host); }
  std::string ns(const std::string& host) const { return tag_ + "-" + host; }
  std::string switch_ns() const { return tag_ + "-switch"; }

  // The dds: block of a host's launch config: its own address, the others as peers.
  std::string dds_block(const std::string& host) const {
    std::string peers;
    for (const auto& [other, other_address] : address_) {
      if (other == host) continue;
      peers += (peers.empty() ? "" : ", ") + other_address;
    }
    return "dds: {profile: semmap_network, interfaces: [" + address(host) + "], peers: [" + peers + "]}\n";
  }

  // semmap-launch CONFIG on `host`, with a private /dev/shm (hosts share no memory).
  std::vector<std::string> launch_on(const std::string& host, const std::string& config) const {
    return {"/usr/sbin/ip", "netns", "exec", ns(host), "unshare", "-m", "sh", "-c",
            "mount -t tmpfs tmpfs /dev/shm && exec " + launcher_path() + " " + config};
  }

  // Packets the switch port of host index `port` received from that host.
  long port_rx_packets(int port) const {
    const CommandResult stats = run_command("ip -s -n " + switch_ns() + " link show port" + std::to_string(port));
    // Line 3 of `ip -s link show`: "RX: bytes packets ...", line 4 the numbers.
    std::istringstream lines(stats.out);
    std::string line;
    for (int i = 0; i < 4 && std::getline(lines, line); ++i) {
    }
    std::istringstream numbers(line);
    long bytes = -1, packets = -1;
    numbers >> bytes >> packets;
    return packets;
  }

  // IPv4 multicast plus broadcast packets the host has sent (its namespace's IpExt counters in
  // /proc/net/netstat; a veth's own "mcast" statistic stays 0 whatever it carries).
  long multicast_and_broadcast_sent(const std::string& host) const {
    const CommandResult netstat = run_command("ip netns exec " + ns(host) + " cat /proc/net/netstat");
    std::istringstream lines(netstat.out);
    std::string names, values;
    while (std::getline(lines, names)) {
      if (names.rfind("IpExt:", 0) != 0 || !std::getline(lines, values)) continue;
      std::istringstream name_fields(names), value_fields(values);
      std::string name, value;
      long total = 0;
      int found = 0;
      while (name_fields >> name && value_fields >> value) {
        if (name == "OutMcastPkts" || name == "OutBcastPkts") {
          total += std::stol(value);
          ++found;
        }
      }
      return found == 2 ? total : -1;
    }
    return -1;
  }

 private:
  std::string tag_;
  std::vector<std::string> hosts_;
  std::string error_;
  std::map<std::string, std::string> address_;
};

std::string skip_reason() {
  if (geteuid() != 0) return "needs root for network namespaces (ip netns)";
  if (!fs::exists("/usr/sbin/ip")) return "needs iproute2 (/usr/sbin/ip)";
  if (!fs::exists("/usr/bin/unshare")) return "needs util-linux unshare";
  return "";
}

std::string robot_config(const SimulatedHosts& hosts, const std::string& robot, int robot_index) {
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  return hosts.dds_block(robot) +
         "launch: {run_until_done: [" + robot + "/sim], linger_s: 2}\n"
         "robots:\n"
         "  - id: " + robot + "\n"
         "    components:\n"
         "      - type: sim\n"
         "        params:\n"
         "          world: " + world + "\n"
         "          robot_index: " + std::to_string(robot_index) + "\n"
         "          real_time_factor: 2\n"
         "          qos: lossless\n"
         "          wait_for_readers: 2\n"  // both robots' odometry
         "          simulation: {duration_s: 6, lidar: {azimuth_step_deg: 0.8}}\n"
         // Both pose graphs, the fleet map and the fleet's occupancy read keyframes.
         "      - {type: odometry, params: {wait_for_keyframe_readers: 4}}\n"
         "      - {type: pose_graph}\n";
}

TEST(MultiHost, TwoRobotHostsAndAFleetHostBuildTheFleetMapOverUdpBetweenTheirOwnAddressesOnly) {
  if (const std::string why = skip_reason(); !why.empty()) GTEST_SKIP() << why;
  const std::string tag = "mh" + std::to_string(getpid() % 100000);
  SimulatedHosts hosts(tag, {"fleet", "robot1", "robot2"});
  if (!hosts.error().empty()) GTEST_SKIP() << "cannot create network namespaces: " << hosts.error();

  const std::string dir = make_temp_dir("multihost");
  // The fleet host: the fleet map of both robots (frames as in config/fleet_two_robots.yaml) and
  // its occupancy grid, recorded with the robots' own poses.
  write_file(dir + "/fleet.yaml",
             hosts.dds_block("fleet") +
                 "robots:\n"
                 "  - id: fleet\n"
                 "    components:\n"
                 "      - type: fleet_map\n"
                 "        params:\n"
                 "          robots:\n"
                 "            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}\n"
                 "            - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2}, people_frame: fleet}\n"
                 "          republish_scans: false\n"
                 "      - {type: occupancy, params: {publish_period_s: 0.5}}\n"
                 "      - type: recorder\n"
                 "        params:\n"
                 "          out_dir: " + dir + "/recorded\n"
                 "          all_robots: true\n"
                 "          topics: [{topic: semmap/poses}, {topic: semmap/map_cloud}, {topic: semmap/occupancy}]\n");
  write_file(dir + "/robot1.yaml", robot_config(hosts, "robot1", 0));
  write_file(dir + "/robot2.yaml", robot_config(hosts, "robot2", 1));

  std::map<std::string, long> multicast_before;
  for (const std::string host : {"fleet", "robot1", "robot2"}) {
    multicast_before[host] = hosts.multicast_and_broadcast_sent(host);
    ASSERT_GE(multicast_before[host], 0) << "no IpExt counters in " << host << "'s /proc/net/netstat";
  }
  const int domain = unique_domain_id();
  LaunchedProcess fleet(hosts.launch_on("fleet", dir + "/fleet.yaml"), domain, dir + "/fleet.log");
  {
    LaunchedProcess robot1(hosts.launch_on("robot1", dir + "/robot1.yaml"), domain, dir + "/robot1.log");
    LaunchedProcess robot2(hosts.launch_on("robot2", dir + "/robot2.yaml"), domain, dir + "/robot2.log");
    ASSERT_EQ(robot1.wait(120s), 0) << robot1.log();
    ASSERT_EQ(robot2.wait(120s), 0) << robot2.log();
  }
  // Map-like topics: the fleet host holds each robot's latest poses; give the last sample time.
  const auto has_poses = [&](const std::string& robot) {
    const std::string path = dir + "/recorded/" + robot + "/poses.tum";
    return fs::exists(path) && read_tum(path).size() >= 3;
  };
  // The fleet's poses: every keyframe of both robots, once both robots' last poses are in.
  const auto fleet_complete = [&] {
    if (!has_poses("robot1") || !has_poses("robot2") || !has_poses("fleet")) return false;
    return read_tum(dir + "/recorded/fleet/poses.tum").size() ==
           read_tum(dir + "/recorded/robot1/poses.tum").size() + read_tum(dir + "/recorded/robot2/poses.tum").size();
  };
  EXPECT_TRUE(eventually(fleet_complete, 20s)) << fleet.log();
  fleet.signal(SIGINT);
  ASSERT_EQ(fleet.wait(30s), 0) << fleet.log();

  // 6 s at 1 m/s: the pose graph has a keyframe about every metre (and the first).
  for (const std::string robot : {"robot1", "robot2"}) {
    const std::string path = dir + "/recorded/" + robot + "/poses.tum";
    ASSERT_TRUE(fs::exists(path)) << robot << "\n" << fleet.log();
    EXPECT_GE(read_tum(path).size(), 4u) << robot;
    EXPECT_FALSE(csv_rows(dir + "/recorded/" + robot + "/map_cloud/index.csv").empty()) << robot;
  }
  // The fleet host made the fleet's occupancy grid from both robots' keyframes.
  EXPECT_TRUE(fs::exists(dir + "/recorded/fleet/occupancy.yaml")) << fleet.log();
  EXPECT_NE(fleet.log().find("robot1: "), std::string::npos) << fleet.log();

  // Every packet went host to host as unicast: the switch saw traffic from each host, and no host
  // sent an IPv4 multicast or broadcast packet (IPv6 is off in the namespaces, so nothing else on
  // them sends any; counted from before the first launcher started).
  for (int port = 0; port < 3; ++port) EXPECT_GT(hosts.port_rx_packets(port), 0) << "port " << port;
  for (const std::string host : {"fleet", "robot1", "robot2"}) {
    EXPECT_EQ(hosts.multicast_and_broadcast_sent(host), multicast_before.at(host)) << host << " sent multicast";
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
