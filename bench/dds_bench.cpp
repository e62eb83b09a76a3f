// DDS latency and throughput for 1 MiB point clouds (87,382 points of packed float32 xyz),
// in-process, over shared memory and over loopback UDP, through semmap's own runtime wrappers.
// The peer row runs the same shared-memory test with Fast DDS's default 512 KiB segment.
//
//   dds_bench [--round-trips N] [--stream N]
//
// Every measurement runs in fresh child processes (a pinger and a ponger, or one process for the
// in-process row), on a DDS domain of its own, so profiles never mix.
#include <sys/wait.h>
#include <unistd.h>

#include <semmap/msg/PointCloudPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/writer.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using semmap::runtime::Participant;
using semmap::runtime::Reader;
using semmap::runtime::TopicSpec;
using semmap::runtime::Writer;
using CloudType = semmap::msg::PointCloudPubSubType;

constexpr std::size_t kPoints = 87382;  // 1,048,584 bytes of xyz
const TopicSpec kPing{"bench/ping", "lossless"};
const TopicSpec kPong{"bench/pong", "lossless"};

struct Options {
  int round_trips = 300;
  int stream = 1000;
  std::string profile = "semmap_local";
  std::string profiles_file;
  std::string role;  // ping, pong, both
  int domain = 0;
};

semmap::msg::PointCloud make_cloud() {
  semmap::msg::PointCloud cloud;
  cloud.robot_id("bench");
  cloud.xyz().resize(3 * kPoints);
  for (std::size_t i = 0; i < cloud.xyz().size(); ++i) cloud.xyz()[i] = static_cast<float>(i % 1000) * 0.01f;
  return cloud;
}

// Counts arrivals and wakes a waiter; the pong side echoes.
struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t count = 0;
  std::uint64_t last_seq = 0;
  void add(std::uint64_t seq) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++count;
      last_seq = seq;
    }
    cv.notify_all();
  }
  bool wait_for(std::uint64_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return count >= n; });
  }
};

semmap::runtime::DdsSettings settings_of(const Options& o) {
  semmap::runtime::DdsSettings s;
  s.domain_id = o.domain;
  s.participant_profile = o.profile;
  s.profiles_file = o.profiles_file;
  return s;
}

// Echoes every ping (round-trip phase) and answers the last of the stream.
void run_pong(std::shared_ptr<Participant> participant, const Options& o, std::atomic<bool>& stop) {
  Writer<CloudType> pong(participant, kPong);
  semmap::msg::PointCloud small;
  small.robot_id("bench");
  const std::uint64_t stream_end = static_cast<std::uint64_t>(o.round_trips + o.stream);
  Reader<CloudType> reader(participant, kPing, [&](const semmap::msg::PointCloud& m) {
    if (m.seq() < static_cast<std::uint64_t>(o.round_trips)) {
      pong.write(m);  // full 1 MiB back
    } else if (m.seq() + 1 == stream_end) {
      small.seq(m.seq());
      pong.write(small);
    }
  });
  while (!stop) std::this_thread::sleep_for(10ms);
}

int run_ping(std::shared_ptr<Participant> participant, const Options& o, const char* label) {
  Inbox inbox;
  Writer<CloudType> ping(participant, kPing);
  Reader<CloudType> reader(participant, kPong, [&](const semmap::msg::PointCloud& m) { inbox.add(m.seq()); });
  if (!ping.wait_for_readers(1, 30s)) {
    std::fprintf(stderr, "%s: no ponger within 30 s\n", label);
    return 1;
  }
  std::this_thread::sleep_for(200ms);  // let the reverse direction match too
  semmap::msg::PointCloud cloud = make_cloud();
  std::vector<double> rtt_ms;
  const int warmup = std::min(20, o.round_trips / 5);
  for (int i = 0; i < o.round_trips; ++i) {
    cloud.seq(static_cast<std::uint64_t>(i));
    const auto t0 = Clock::now();
    ping.write(cloud);
    if (!inbox.wait_for(static_cast<std::uint64_t>(i + 1), 10s)) {
      std::fprintf(stderr, "%s: round trip %d timed out\n", label, i);
      return 1;
    }
    if (i >= warmup) rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(rtt_ms.begin(), rtt_ms.end());
  const auto t0 = Clock::now();
  for (int i = 0; i < o.stream; ++i) {
    cloud.seq(static_cast<std::uint64_t>(o.round_trips + i));
    if (!ping.write(cloud)) {
      std::fprintf(stderr, "%s: stream write %d failed\n", label, i);
      return 1;
    }
  }
  if (!inbox.wait_for(static_cast<std::uint64_t>(o.round_trips + 1), 60s)) {
    std::fprintf(stderr, "%s: stream end not acknowledged\n", label);
    return 1;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const double mib = o.stream * (3.0 * kPoints * sizeof(float)) / (1024.0 * 1024.0);
  std::printf("| %s | %.3f | %.3f | %.3f | %.0f |\n", label, rtt_ms[rtt_ms.size() / 2],
              rtt_ms[rtt_ms.size() * 9 / 10], rtt_ms.back(), mib / seconds);
  std::fflush(stdout);
  return 0;
}

int run_role(const Options& o, const char* label) {
  auto participant = std::make_shared<Participant>(settings_of(o), std::string("dds_bench_") + o.role);
  std::atomic<bool> stop{false};
  if (o.role == "pong") {
    // Ends when the pinger's process group signals it (SIGTERM default action).
    run_pong(participant, o, stop);
    return 0;
  }
  if (o.role == "both") {
    std::thread pong([&] { run_pong(participant, o, stop); });
    const int rc = run_ping(participant, o, label);
    stop = true;
    pong.join();
    return rc;
  }
  return run_ping(participant, o, label);
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return pid;
}

int measure(const Options& o, const std::string& label, bool two_processes, int domain) {
  std::vector<std::string> base = {"dds_bench", "--round-trips", std::to_string(o.round_trips), "--stream",
                                   std::to_string(o.stream), "--profile", o.profile, "--domain", std::to_string(domain),
                                   "--label", label};
  if (!o.profiles_file.empty()) {
    base.push_back("--profiles-file");
    base.push_back(o.profiles_file);
  }
  auto with_role = [&](const std::string& role) {
    auto args = base;
    args.push_back("--role");
    args.push_back(role);
    return args;
  };
  pid_t pong = -1;
  if (two_processes) pong = spawn(with_role("pong"));
  const pid_t ping = spawn(with_role(two_processes ? "ping" : "both"));
  int status = 0;
  waitpid(ping, &status, 0);
  if (pong > 0) {
    kill(pong, SIGTERM);
    int pong_status;
    waitpid(pong, &pong_status, 0);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string label;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--round-trips") o.round_trips = std::stoi(value);
    else if (key == "--stream") o.stream = std::stoi(value);
    else if (key == "--profile") o.profile = value;
    else if (key == "--profiles-file") o.profiles_file = value;
    else if (key == "--role") o.role = value;
    else if (key == "--domain") o.domain = std::stoi(value);
    else if (key == "--label") label = value;
    else {
      std::fprintf(stderr, "usage: dds_bench [--round-trips N] [--stream N]\n");
      return 2;
    }
  }
  if (o.round_trips < 5 || o.stream < 1) {
    std::fprintf(stderr, "dds_bench: --round-trips must be >= 5 and --stream >= 1\n");
    return 2;
  }
  if (!o.role.empty()) return run_role(o, label.c_str());

  const int domain0 = 200 + static_cast<int>(getpid() % 25);
  std::printf("1 MiB clouds (%zu points, %zu bytes of xyz), %d round trips (median, p90, max after warm-up),"
              " then a lossless stream of %d\n\n",
              kPoints, 3 * kPoints * sizeof(float), o.round_trips, o.stream);
  std::printf("| path | RTT median ms | RTT p90 ms | RTT max ms | stream MiB/s |\n");
  std::printf("|---|---|---|---|---|\n");
  std::fflush(stdout);
  int failures = 0;
  Options local = o;
  failures += measure(local, "in-process (semmap_local)", false, domain0) != 0;
  failures += measure(local, "shared memory, 2 processes (semmap_local, 16 MiB segment)", true, domain0 + 1) != 0;
  Options udp = o;
  udp.profile = "semmap_udp_loopback";
  failures += measure(udp, "UDP 127.0.0.1, 2 processes (semmap_udp_loopback)", true, domain0 + 2) != 0;
  Options peer = o;
  peer.profiles_file = std::string(SEMMAP_SOURCE_DIR) + "/bench/fastdds_default_shm.xml";
  failures += measure(peer, "peer: Fast DDS default 512 KiB SHM segment, 2 processes", true, domain0 + 3) != 0;
  return failures == 0 ? 0 : 1;
}
