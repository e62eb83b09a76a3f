// The default DDS profile keeps every packet on this machine: every UDP socket a running launcher
// holds is bound to 127.0.0.1, and it joins no multicast group on any interface.
#include <dirent.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "process_harness.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;

std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(entry.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

// Local addresses ("0100007F:1CE8") of the UDP sockets in `inodes`, from /proc/net/udp.
std::vector<std::string> udp_local_addresses(const std::set<std::string>& inodes) {
  std::vector<std::string> addresses;
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retrnsmt, uid, timeout, inode;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retrnsmt >> uid >> timeout >> inode;
    if (inodes.count(inode)) addresses.push_back(local);
  }
  return addresses;
}

TEST(LocalOnly, DefaultProfileBindsLoopbackOnlyAndJoinsNoMulticastGroup) {
  const std::string dir = make_temp_dir("local_only");
  write_file(dir + "/c.yaml",
             "robots:\n  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 5, loops: 0, synthetic: {scan_count: 5, points_per_ring: 50}}}\n"
             "      - {type: recorder, params: {out_dir: " + dir + "/out, topics: [{topic: semmap/scans, write_clouds: false}]}}\n");
  const std::string igmp_before = read_file("/proc/net/igmp");
  LaunchedProcess launcher({launcher_path(), dir + "/c.yaml"}, unique_domain_id(), dir + "/log");
  ASSERT_TRUE(eventually([&] { return csv_rows(dir + "/out/r1/scans/index.csv").size() >= 3; }, 30s)) << launcher.log();

  const std::vector<std::string> addresses = udp_local_addresses(socket_inodes(launcher.pid()));
  ASSERT_FALSE(addresses.empty()) << "expected the launcher to hold UDP sockets (discovery on 127.0.0.1)";
  for (const std::string& address : addresses) {
    EXPECT_EQ(address.substr(0, 8), "0100007F") << "a UDP socket is bound to " << address << ", not 127.0.0.1";
  }
  // Fast DDS's default would join 239.255.0.1 on the machine's interfaces; ours joins nothing.
  EXPECT_EQ(read_file("/proc/net/igmp"), igmp_before);
  EXPECT_EQ(read_file("/proc/net/igmp").find("0100FFEF"), std::string::npos);  // 239.255.0.1 as /proc prints it

  launcher.signal(SIGTERM);
  EXPECT_EQ(launcher.wait(20s), 0) << launcher.log();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
