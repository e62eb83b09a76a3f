// DDS Security end to end, real processes over real Fast DDS on a domain of the test's own:
// scripts/make_security.sh makes the credentials, semmap_dds_probe processes write and read
// semmap/occupancy (map QoS, as the fleet map goes out) with the config's dds.security block or
// without it. Participants with credentials exchange the map; one without credentials neither
// receives it nor gets its own samples into a secure reader; one whose permissions only allow
// subscribing cannot create a writer. A capture of the loopback interface shows that the secure
// map and its topic name never cross it in clear text, and the launcher runs with credentials.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "process_harness.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;

std::string probe_path() { return std::string(SEMMAP_BINARY_DIR) + "/bin/semmap_dds_probe"; }

// Runs scripts/make_security.sh OUT NAMES...; false (with its output in `log`) when it fails.
bool make_credentials(const std::string& out, const std::string& names, std::string& log) {
  const std::string log_path = out + ".log";
  const std::string command =
      std::string(SEMMAP_SOURCE_DIR) + "/scripts/make_security.sh " + out + " " + names + " > " + log_path + " 2>&1";
  const int rc = std::system(command.c_str());
  log = read_file(log_path);
  return rc == 0;
}

std::vector<std::string> lines_starting(const std::string& log, const std::string& prefix) {
  std::vector<std::string> lines;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) lines.push_back(line.substr(prefix.size()));
  }
  return lines;
}

// robot_ids of the grids a reader printed.
std::set<std::string> received_robots(const std::string& log) {
  std::set<std::string> robots;
  for (const std::string& rest : lines_starting(log, "RECEIVED ")) robots.insert(rest.substr(0, rest.find(' ')));
  return robots;
}

// The latest "MATCHED n" a probe printed (0 before any).
int last_matched(const std::string& log) {
  const auto lines = lines_starting(log, "MATCHED ");
  return lines.empty() ? 0 : std::stoi(lines.back());
}

// Captures the UDP packets on the loopback interface (AF_PACKET, needs CAP_NET_RAW) and remembers
// which of the given byte strings appeared in a packet to which DDS domain. Fast DDS's ports of
// domain d are 7400 + 250 d ... + 249 (RTPS port mapping, PB 7400, DG 250); other processes on the
// machine (other tests, other domains) are told apart by that.
class LoopbackSniffer {
 public:
  explicit LoopbackSniffer(std::vector<std::string> needles) : needles_(std::move(needles)) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    // A large buffer, so a busy loopback (other tests, other builds) does not drop the few
    // discovery packets that carry the topic names.
    const int buffer_bytes = 32 << 20;
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer_bytes, sizeof(buffer_bytes)) != 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer_bytes, sizeof(buffer_bytes));
    }
    sockaddr_ll address{};
    address.sll_family = AF_PACKET;
    address.sll_protocol = htons(ETH_P_ALL);
    address.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (address.sll_ifindex == 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { run(); });
  }
  ~LoopbackSniffer() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool capturing() const { return fd_ >= 0; }
  bool seen(const std::string& needle, int domain) {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_.count({needle, domain}) > 0;
  }
  std::size_t packets() const { return packets_; }

 private:
  void run() {
    std::vector<char> buffer(70000);
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) continue;
      // Ethernet header (14 bytes on lo), IPv4 with its IHL, then UDP: destination port at +2.
      const auto* bytes = reinterpret_cast<const unsigned char*>(buffer.data());
      if (n < 14 + 20 + 8 || bytes[12] != 0x08 || bytes[13] != 0x00 || bytes[14 + 9] != IPPROTO_UDP) continue;
      const std::size_t udp = 14 + 4 * static_cast<std::size_t>(bytes[14] & 0x0f);
      if (static_cast<std::size_t>(n) < udp + 8) continue;
      const int port = bytes[udp + 2] << 8 | bytes[udp + 3];
      if (port < 7400) continue;
      const int domain = (port - 7400) / 250;
      ++packets_;
      const std::string_view packet(buffer.data(), static_cast<std::size_t>(n));
      for (const std::string& needle : needles_) {
        if (packet.find(needle) != std::string_view::npos) {
          std::lock_guard<std::mutex> lock(mutex_);
          seen_.insert({needle, domain});
        }
      }
    }
  }
  std::vector<std::string> needles_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> packets_{0};
  std::thread thread_;
  std::mutex mutex_;
  std::set<std::pair<std::string, int>> seen_;
};

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
      GTEST_SKIP() << "openssl is not installed (Debian package openssl; scripts/setup.sh installs it)";
    }
    dir_ = make_temp_dir("security");
    std::string log;
    ASSERT_TRUE(make_credentials(dir_ + "/creds", "fleet manager:ro", log)) << log;
    write_file(dir_ + "/fleet.yaml", "dds:\n  security: {dir: creds, identity: fleet}\n");
    write_file(dir_ + "/manager.yaml", "dds:\n  security: {dir: creds, identity: manager}\n");
    write_file(dir_ + "/plain.yaml", "dds:\n  profile: semmap_local\n");
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::vector<std::string> probe(const std::string& config, const std::string& role, const std::string& robot = "") {
    std::vector<std::string> args = {probe_path(), "--config", dir_ + "/" + config, "--role", role};
    if (!robot.empty()) args.insert(args.end(), {"--robot-id", robot});
    return args;
  }
  std::string dir_;
};

TEST_F(Security, OnlyParticipantsWithCredentialsReadAndWriteTheMapTopic) {
  const int domain = unique_domain_id();
  LaunchedProcess secure_writer(probe("fleet.yaml", "write", "fleet"), domain, dir_ + "/secure_writer.log");
  LaunchedProcess secure_reader(probe("manager.yaml", "read"), domain, dir_ + "/secure_reader.log");
  LaunchedProcess plain_reader(probe("plain.yaml", "read"), domain, dir_ + "/plain_reader.log");
  LaunchedProcess plain_writer(probe("plain.yaml", "write", "intruder"), domain, dir_ + "/plain_writer.log");
  auto all_logs = [&] {
    return "--- secure writer:\n" + secure_writer.log() + "--- secure reader:\n" + secure_reader.log() +
           "--- plain reader:\n" + plain_reader.log() + "--- plain writer:\n" + plain_writer.log();
  };

  // (a) With credentials: the secure reader authenticates, matches and receives the fleet's map.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually([&] { return received_robots(secure_reader.log()).count("fleet") > 0; }, 30s)) << all_logs();
  const double secure_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Control: the two plain participants do talk to each other on this domain and topic, so the
  // plain reader's silence below is the security's doing, not a broken reader.
  ASSERT_TRUE(eventually([&] { return received_robots(plain_reader.log()).count("intruder") > 0; }, 30s))
      << all_logs();

  // (d) Credentials whose permissions only allow subscribing: no writer on the topic.
  LaunchedProcess denied_writer(probe("manager.yaml", "write", "manager"), domain, dir_ + "/denied_writer.log");
  EXPECT_EQ(denied_writer.wait(30s), 3) << denied_writer.log();
  EXPECT_EQ(lines_starting(denied_writer.log(), "WROTE ").size(), 0u) << denied_writer.log();
  EXPECT_NE(denied_writer.log().find("REFUSED: cannot create a writer on semmap/occupancy"), std::string::npos)
      << denied_writer.log();

  // Wait: every participant re-announces itself every 3 s (Fast DDS's SPDP announcement period);
  // 4 s more after both pairs already exchange data gives a plain participant at least one more
  // announcement of the secure ones to match on, were it accepted. The secure pair needed secure_s.
  const std::size_t written_before = lines_starting(secure_writer.log(), "WROTE ").size();
  std::this_thread::sleep_for(4s);
  const std::size_t written_during = lines_starting(secure_writer.log(), "WROTE ").size() - written_before;
  EXPECT_GE(written_during, 20u) << "the secure writer (every 100 ms) should have kept writing";
  std::cout << "secure reader received after " << secure_s << " s; " << written_during
            << " more grids written during the 4 s wait\n";

  // (b) Without credentials: nothing of the secure writer arrives, and it never matches.
  EXPECT_EQ(received_robots(plain_reader.log()), std::set<std::string>{"intruder"}) << all_logs();
  EXPECT_EQ(last_matched(plain_reader.log()), 1) << "the plain reader matched a secure writer\n" << all_logs();
  // (c) A writer without credentials (and the refused one) does not reach the secure reader.
  EXPECT_EQ(received_robots(secure_reader.log()), std::set<std::string>{"fleet"}) << all_logs();
  EXPECT_EQ(last_matched(secure_reader.log()), 1) << all_logs();
  EXPECT_EQ(last_matched(secure_writer.log()), 1) << "only the secure reader should match\n" << all_logs();

  for (LaunchedProcess* p : {&secure_writer, &secure_reader, &plain_reader, &plain_writer}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(20s), 0) << p->log();
  }
}

TEST_F(Security, TheLauncherAndItsOwnProcessComponentsTalkSecurelyAndStayLocal) {
  // A player thread in the launcher and a recorder in a process of its own: two participants,
  // both with robot1's credentials, exchanging semmap/scans (covered by the semmap/* rule).
  std::string log;
  ASSERT_TRUE(make_credentials(dir_ + "/creds", "robot1", log)) << log;
  write_file(dir_ + "/launch.yaml",
             "dds:\n  security: {dir: creds, identity: robot1}\n"
             "robots:\n  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 10, loops: 0, synthetic: {scan_count: 5, points_per_ring: 50}}}\n"
             "      - {type: recorder, process: own, params: {out_dir: " + dir_ +
                 "/out, topics: [{topic: semmap/scans, write_clouds: false}]}}\n");
  const std::string igmp_before = read_file("/proc/net/igmp");
  LaunchedProcess launcher({launcher_path(), dir_ + "/launch.yaml"}, unique_domain_id(), dir_ + "/launch.log");
  EXPECT_TRUE(eventually([&] { return csv_rows(dir_ + "/out/r1/scans/index.csv").size() >= 3; }, 30s))
      << launcher.log();
  EXPECT_NE(launcher.log().find("DDS Security as " + dir_ + "/creds/robot1/cert.pem"), std::string::npos)
      << launcher.log();
  // Security adds no transport: still no multicast group joined (semmap_local).
  EXPECT_EQ(read_file("/proc/net/igmp"), igmp_before);
  launcher.signal(SIGTERM);
  EXPECT_EQ(launcher.wait(20s), 0) << launcher.log();
}

TEST_F(Security, NeitherTheMapNorItsTopicNameIsReadableOnTheWire) {
  // Over UDP only (semmap_udp_loopback), so every byte crosses the loopback interface. A plain pair
  // on semmap/pick_slots and a secure pair on semmap/occupancy run side by side; each writer's
  // robot_id is a marker. The plain pair's marker and topic name must show up in the capture (the
  // sniffer works); the secure pair's (payload: data protection; topic name: discovery protection)
  // must not.
  const std::string plain_marker = "plainmarker" + std::to_string(getpid());
  const std::string secret_marker = "secretmarker" + std::to_string(getpid());
  LoopbackSniffer sniffer({plain_marker, secret_marker, "semmap/pick_slots", "semmap/occupancy"});
  if (!sniffer.capturing()) GTEST_SKIP() << "cannot capture on lo (AF_PACKET needs CAP_NET_RAW)";
  write_file(dir_ + "/udp_fleet.yaml",
             "dds:\n  profile: semmap_udp_loopback\n  security: {dir: creds, identity: fleet}\n");
  write_file(dir_ + "/udp_manager.yaml",
             "dds:\n  profile: semmap_udp_loopback\n  security: {dir: creds, identity: manager}\n");
  write_file(dir_ + "/udp_plain.yaml", "dds:\n  profile: semmap_udp_loopback\n");
  auto with_topic = [](std::vector<std::string> args, const std::string& topic) {
    args.insert(args.end(), {"--topic", topic});
    return args;
  };
  const int secure_domain = unique_domain_id(), plain_domain = unique_domain_id();
  LaunchedProcess secure_writer(with_topic(probe("udp_fleet.yaml", "write", secret_marker), "semmap/occupancy"),
                                secure_domain, dir_ + "/w.log");
  LaunchedProcess secure_reader(with_topic(probe("udp_manager.yaml", "read"), "semmap/occupancy"), secure_domain,
                                dir_ + "/r.log");
  LaunchedProcess plain_writer(with_topic(probe("udp_plain.yaml", "write", plain_marker), "semmap/pick_slots"),
                               plain_domain, dir_ + "/pw.log");
  LaunchedProcess plain_reader(with_topic(probe("udp_plain.yaml", "read"), "semmap/pick_slots"), plain_domain,
                               dir_ + "/pr.log");
  ASSERT_TRUE(eventually([&] { return received_robots(secure_reader.log()).count(secret_marker) > 0; }, 30s))
      << secure_writer.log() << secure_reader.log();
  ASSERT_TRUE(eventually([&] { return received_robots(plain_reader.log()).count(plain_marker) > 0; }, 30s))
      << plain_writer.log() << plain_reader.log();
  std::this_thread::sleep_for(1s);  // ~10 more grids of each writer on the wire
  EXPECT_TRUE(sniffer.seen(plain_marker, plain_domain)) << sniffer.packets() << " packets captured";
  EXPECT_TRUE(sniffer.seen("semmap/pick_slots", plain_domain)) << sniffer.packets() << " packets captured";
  EXPECT_FALSE(sniffer.seen(secret_marker, secure_domain)) << "the secure writer's payload crossed lo in clear text";
  EXPECT_FALSE(sniffer.seen("semmap/occupancy", secure_domain)) << "the secure topic's name crossed lo in clear text";
}

TEST_F(Security, AMissingFileIsNamedWithItsKey) {
  std::filesystem::remove(dir_ + "/creds/fleet/key.pem");
  const std::string config = dir_ + "/launch.yaml";
  write_file(config,
             "dds:\n  security:\n    dir: creds\n    identity: fleet\n"
             "robots:\n  - id: r1\n    components:\n      - {type: player, params: {synthetic: {scan_count: 1}}}\n");
  LaunchedProcess check({launcher_path(), "--check", config}, unique_domain_id(), dir_ + "/check.log");
  EXPECT_EQ(check.wait(30s), 2) << check.log();
  EXPECT_NE(check.log().find("dds.security.private_key: " + dir_ + "/creds/fleet/key.pem: no such file"),
            std::string::npos)
      << check.log();

  // The probe reads the same block with the same code: the same message.
  LaunchedProcess probe_run(probe("fleet.yaml", "write", "fleet"), unique_domain_id(), dir_ + "/probe.log");
  EXPECT_EQ(probe_run.wait(30s), 2) << probe_run.log();
  EXPECT_NE(probe_run.log().find("dds.security.private_key"), std::string::npos) << probe_run.log();
}

}  // namespace
}  // namespace semmap::testing
