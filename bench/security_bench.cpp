// The cost of DDS Security on a map message: round trips of an OccupancyGrid between two processes
// over semmap_local (shared memory + loopback UDP), without security and with the builtin plugins
// (PKI-DH authentication, AES-GCM encryption of data, metadata, discovery and liveliness as
// scripts/make_security.sh's governance asks), at two map sizes. Also the time from creating the
// participants to the first match (discovery, plus the authentication handshake when secure).
//
//   security_bench [--round-trips N]
//
// Credentials come from scripts/make_security.sh in a temporary directory. Topics are
// semmap/bench_ping and semmap/bench_pong (map QoS), which the governance's semmap/* rule covers.
#include <sys/wait.h>
#include <unistd.h>

#include <semmap/msg/OccupancyGridPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/writer.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using GridType = semmap::msg::OccupancyGridPubSubType;
using semmap::runtime::Participant;
using semmap::runtime::TopicSpec;

const TopicSpec kPing{"semmap/bench_ping", "map"};
const TopicSpec kPong{"semmap/bench_pong", "map"};

struct Options {
  int round_trips = 300;
  int side_cells = 100;
  std::string role;      // ping or pong (internal)
  std::string creds;     // credentials directory; empty: no security
  std::string identity;  // who this process is
  int domain = 0;
};

semmap::runtime::DdsSettings settings_of(const Options& o) {
  semmap::runtime::DdsSettings s;
  s.domain_id = o.domain;
  if (!o.creds.empty()) s.security = semmap::runtime::DdsSecurity::from_dir(o.creds, o.identity);
  return s;
}

int run_pong(const Options& o) {
  auto participant = std::make_shared<Participant>(settings_of(o), "security_bench_pong");
  semmap::runtime::Writer<GridType> pong(participant, kPong);
  semmap::runtime::Reader<GridType> reader(participant, kPing, [&](const semmap::msg::OccupancyGrid& g) {
    pong.write(g);  // the whole grid back
  });
  while (true) std::this_thread::sleep_for(100ms);  // ends by SIGTERM
}

int run_ping(const Options& o, const std::string& label) {
  const auto t_start = Clock::now();
  auto participant = std::make_shared<Participant>(settings_of(o), "security_bench_ping");
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t last_version = 0;
  semmap::runtime::Writer<GridType> ping(participant, kPing);
  semmap::runtime::Reader<GridType> reader(participant, kPong, [&](const semmap::msg::OccupancyGrid& g) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      last_version = g.version();
    }
    cv.notify_all();
  });
  if (!ping.wait_for_readers(1, 30s)) {
    std::fprintf(stderr, "%s: no ponger within 30 s\n", label.c_str());
    return 1;
  }
  while (reader.matched_writers() < 1) std::this_thread::sleep_for(1ms);
  const double match_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();

  semmap::msg::OccupancyGrid grid;
  grid.robot_id("fleet");
  grid.resolution_m(0.05);
  grid.width(static_cast<std::uint32_t>(o.side_cells));
  grid.height(static_cast<std::uint32_t>(o.side_cells));
  grid.cells().resize(static_cast<std::size_t>(o.side_cells) * o.side_cells);
  for (std::size_t i = 0; i < grid.cells().size(); ++i) grid.cells()[i] = static_cast<std::uint8_t>(i % 101);
  std::vector<double> rtt_ms;
  const int warmup = std::min(20, o.round_trips / 5);
  for (int i = 1; i <= o.round_trips; ++i) {
    grid.version(static_cast<std::uint64_t>(i));
    const auto t0 = Clock::now();
    ping.write(grid);
    std::unique_lock<std::mutex> lock(mutex);
    if (!cv.wait_for(lock, 10s, [&] { return last_version >= static_cast<std::uint64_t>(i); })) {
      std::fprintf(stderr, "%s: round trip %d timed out\n", label.c_str(), i);
      return 1;
    }
    if (i > warmup) rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(rtt_ms.begin(), rtt_ms.end());
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.0f |\n", label.c_str(), grid.cells().size(),
              rtt_ms[rtt_ms.size() / 2], rtt_ms[rtt_ms.size() * 9 / 10], rtt_ms.back(), match_ms);
  std::fflush(stdout);
  return 0;
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return pid;
}

int measure(const Options& o, const std::string& label, int domain) {
  auto args = [&](const std::string& role, const std::string& identity) {
    std::vector<std::string> a = {"security_bench", "--round-trips", std::to_string(o.round_trips), "--side-cells",
                                  std::to_string(o.side_cells), "--domain", std::to_string(domain), "--role", role,
                                  "--label", label};
    if (!o.creds.empty()) a.insert(a.end(), {"--creds", o.creds, "--identity", identity});
    return a;
  };
  const pid_t pong = spawn(args("pong", "robot1"));
  const pid_t ping = spawn(args("ping", "fleet"));
  int status = 0;
  waitpid(ping, &status, 0);
  kill(pong, SIGTERM);
  int pong_status = 0;
  waitpid(pong, &pong_status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string label;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--round-trips") o.round_trips = std::stoi(value);
    else if (key == "--side-cells") o.side_cells = std::stoi(value);
    else if (key == "--role") o.role = value;
    else if (key == "--creds") o.creds = value;
    else if (key == "--identity") o.identity = value;
    else if (key == "--domain") o.domain = std::stoi(value);
    else if (key == "--label") label = value;
    else {
      std::fprintf(stderr, "usage: security_bench [--round-trips N]\n");
      return 2;
    }
  }
  if (o.round_trips < 5) {
    std::fprintf(stderr, "security_bench: --round-trips must be >= 5\n");
    return 2;
  }
  try {
    if (o.role == "pong") return run_pong(o);
    if (o.role == "ping") return run_ping(o, label);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "security_bench %s: %s\n", o.role.c_str(), e.what());
    return 1;
  }

  const std::string creds =
      (std::filesystem::temp_directory_path() / ("semmap_security_bench_" + std::to_string(getpid()))).string();
  const std::string make = std::string(SEMMAP_SOURCE_DIR) + "/scripts/make_security.sh " + creds +
                           " robot1 fleet > /dev/null";
  if (std::system(make.c_str()) != 0) {
    std::fprintf(stderr, "security_bench: %s failed\n", make.c_str());
    return 1;
  }
  const int domain0 = 200 + static_cast<int>(getpid() % 25);
  std::printf("OccupancyGrid round trips between two processes over semmap_local, %d per row (median, p90,"
              " max after warm-up); match: participant creation to both endpoints matched\n\n",
              o.round_trips);
  std::printf("| path | cells | RTT median ms | RTT p90 ms | RTT max ms | match ms |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  int failures = 0;
  int domain = domain0;
  for (const int side : {100, 1000}) {
    Options plain = o;
    plain.side_cells = side;
    failures += measure(plain, "plain (no security)", domain++) != 0;
    Options secure = plain;
    secure.creds = creds;
    failures += measure(secure, "DDS Security (PKI-DH + AES-GCM)", domain++) != 0;
  }
  std::filesystem::remove_all(creds);
  return failures == 0 ? 0 : 1;
}
