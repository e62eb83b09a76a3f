// semmap_cyclone_client: a fleet manager's view of semmap through a second, independent DDS
// implementation. It joins semmap's domain with Cyclone DDS (C API, types compiled from semmap's
// idl/ by Cyclone's idlc), reads the map topics RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 like
// semmap's `map` profile, and writes what it got for one robot (instance key robot_id) to out_dir:
//   occupancy.yaml + .pgm    semmap/occupancy, as semmap's map_server writer does
//   decluttered.yaml + .pgm  semmap/decluttered
//   slots.json               semmap/pick_slots, semmap's pick-slot JSON
//   summary.json             every topic: matched writers, robots seen, when the first sample came,
//                            the latest sample's version, sizes and CRC-32 of its bulk data, and
//                            for a topic that did not arrive, why (no writer, another type name,
//                            QoS, or writers matched but nothing deserialised: another IDL layout)
// It ends when every required topic has a sample of the robot and nothing new came for quiet_s,
// or at timeout_s. Exit 0: all required arrived; 1: some did not; 3: a type mismatch was seen;
// 2: bad arguments or Cyclone could not start.

#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "received_maps.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pick_slots.hpp"

namespace semmap::interop {
namespace {

using Clock = std::chrono::steady_clock;

struct ClientOptions {
  int domain_id = 0;                 // default: $SEMMAP_DOMAIN_ID, else 0
  std::string robot_id = "fleet";    // the instance to collect; "fleet" is the fleet map's
  std::vector<std::string> topics;   // default: every map topic a fleet manager reads
  std::vector<std::string> require;  // default: all of topics
  double timeout_s = 20.0;           // s to wait for the required topics
  double quiet_s = 1.0;              // s without a new sample before the latest counts as final
  std::string out_dir;
  std::string cyclone_config = SEMMAP_CYCLONE_DEFAULT_CONFIG;  // Cyclone XML (config/dds/cyclone_local.xml)
};

// One topic the client reads, and what came on it.
struct TopicState {
  std::string name;
  const dds_topic_descriptor_t* descriptor = nullptr;
  // Converts one valid sample of `robot` (the one asked for): its summary, and the files to write.
  std::function<void(const void* sample, TopicState& self)> on_robot_sample;
  std::function<std::string(const void* sample)> robot_of_sample;

  dds_entity_t reader = 0;
  std::size_t samples = 0;                   // valid samples of any robot
  std::set<std::string> robots;              // instances seen
  std::optional<double> first_sample_s;      // of the robot asked for, s after the client started
  nlohmann::json latest;                     // summary of its latest sample
  std::function<void(const std::string& dir)> write_files;  // files of its latest sample
  std::set<std::string> other_type_names;    // writers of this topic name with another type name
  std::uint32_t matched_writers = 0;
  std::optional<double> first_matched_s;    // when a writer first matched
  std::size_t undeserialisable = 0;          // samples Cyclone could not deserialise (its warning)
  std::uint32_t incompatible_qos = 0;
  std::uint32_t last_incompatible_policy = 0;
  std::string conversion_error;              // a sample that arrived but is inconsistent
};

template <typename Msg>
TopicState make_topic(std::string name, const dds_topic_descriptor_t& descriptor,
                      std::function<void(const Msg&, TopicState&)> on_sample) {
  TopicState t;
  t.name = std::move(name);
  t.descriptor = &descriptor;
  t.on_robot_sample = [on_sample](const void* sample, TopicState& self) {
    on_sample(*static_cast<const Msg*>(sample), self);
  };
  t.robot_of_sample = [](const void* sample) { return robot_of(static_cast<const Msg*>(sample)->robot_id); };
  return t;
}

std::vector<TopicState> all_topics() {
  std::vector<TopicState> topics;
  topics.push_back(make_topic<semmap_msg_OccupancyGrid>(
      "semmap/occupancy", semmap_msg_OccupancyGrid_desc, [](const semmap_msg_OccupancyGrid& m, TopicState& t) {
        t.latest = summary(m);
        t.write_files = [grid = to_grid(m)](const std::string& dir) { write_map_server(dir + "/occupancy.yaml", grid); };
      }));
  topics.push_back(make_topic<semmap_msg_DeclutteredGrid>(
      "semmap/decluttered", semmap_msg_DeclutteredGrid_desc, [](const semmap_msg_DeclutteredGrid& m, TopicState& t) {
        t.latest = summary(m);
        t.write_files = [grid = to_grid(m)](const std::string& dir) {
          write_map_server(dir + "/decluttered.yaml", grid);
        };
      }));
  topics.push_back(make_topic<semmap_msg_PickSlots>(
      "semmap/pick_slots", semmap_msg_PickSlots_desc, [](const semmap_msg_PickSlots& m, TopicState& t) {
        t.latest = summary(m);
        t.write_files = [slots = to_pick_slots(m)](const std::string& dir) {
          write_pick_slots(dir + "/slots.json", slots);
        };
      }));
  topics.push_back(make_topic<semmap_msg_StorageRegions>(
      "semmap/storage", semmap_msg_StorageRegions_desc,
      [](const semmap_msg_StorageRegions& m, TopicState& t) { t.latest = summary(m); }));
  topics.push_back(make_topic<semmap_msg_FlowMap>("semmap/flow", semmap_msg_FlowMap_desc,
                                                  [](const semmap_msg_FlowMap& m, TopicState& t) { t.latest = summary(m); }));
  topics.push_back(make_topic<semmap_msg_PlaceCategories>(
      "semmap/places", semmap_msg_PlaceCategories_desc,
      [](const semmap_msg_PlaceCategories& m, TopicState& t) { t.latest = summary(m); }));
  return topics;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const char* policy_name(std::uint32_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "data representation";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "type consistency";
    default: return "another policy";
  }
}

// Cyclone's log messages: "deserialization <topic>/<type> failed" is counted per topic (a writer
// whose type has our name but another layout: another IDL version). Called on Cyclone's receive
// threads. Printing them is left to Cyclone's tracing (cyclone_local.xml: warnings to stderr).
struct CycloneLog {
  std::mutex mutex;
  std::map<std::string, std::size_t> undeserialisable;  // by topic name
  std::vector<std::string> topic_names;

  static void sink(void* self, const dds_log_data_t* data) {
    auto* log = static_cast<CycloneLog*>(self);
    const std::string message(data->message, data->size);
    std::lock_guard<std::mutex> lock(log->mutex);
    for (const std::string& name : log->topic_names) {
      if (message.find("deserialization " + name + "/") != std::string::npos) ++log->undeserialisable[name];
    }
  }
};

// A writer matched at least this long and nothing arrived: over loopback a sample takes
// milliseconds, so it is not on its way.
constexpr double kMatchedLongEnough_s = 1.0;

// Why a required topic has no sample of the robot, in words a fleet operator can act on.
std::string problem_of(const TopicState& t, const ClientOptions& options, double elapsed_s) {
  if (!t.conversion_error.empty()) return "a sample arrived but is inconsistent: " + t.conversion_error;
  if (!t.other_type_names.empty()) {
    std::string names;
    for (const std::string& n : t.other_type_names) names += (names.empty() ? "'" : ", '") + n + "'";
    return "IDL mismatch: the writers publish type " + names + ", this client was built for '" +
           t.descriptor->m_typename + "'; types of different names never match (another IDL version?)";
  }
  if (t.incompatible_qos > 0) {
    return std::string("QoS incompatible with the writers (") + policy_name(t.last_incompatible_policy) +
           "): semmap's map topics are RELIABLE + TRANSIENT_LOCAL";
  }
  if (t.undeserialisable > 0) {
    return "IDL mismatch: " + std::to_string(t.undeserialisable) + " sample(s) from the " +
           std::to_string(t.matched_writers) + " matched writer(s) could not be deserialised: same type name '" +
           t.descriptor->m_typename + "', another layout (another IDL version); Cyclone dropped them";
  }
  if (t.matched_writers > 0 && t.samples == 0 && elapsed_s - t.first_matched_s.value_or(elapsed_s) >= kMatchedLongEnough_s) {
    return std::to_string(t.matched_writers) + " writer(s) matched (same type name '" + t.descriptor->m_typename +
           "') for " + std::to_string(elapsed_s - *t.first_matched_s) +
           " s but no sample could be read: the writers' IDL likely has another layout (another IDL version)";
  }
  if (t.matched_writers > 0 && t.samples == 0) {
    return "a writer matched only " + std::to_string(elapsed_s - t.first_matched_s.value_or(elapsed_s)) +
           " s before the timeout and nothing came yet: a longer --timeout-s may do";
  }
  if (t.matched_writers > 0) {
    std::string seen;
    for (const std::string& r : t.robots) seen += (seen.empty() ? "" : ", ") + r;
    return "samples of robot(s) [" + seen + "] but none of '" + options.robot_id + "'";
  }
  return "no writer discovered on domain " + std::to_string(options.domain_id) + " (is semmap running there?)";
}

int run(const ClientOptions& options) {
  const auto started = Clock::now();
  const auto seconds_since_start = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };

  std::vector<TopicState> topics;
  for (TopicState& t : all_topics()) {
    for (const std::string& name : options.topics) {
      if (name == t.name) topics.push_back(std::move(t));
    }
  }

  // Cyclone's own configuration, not the environment's: this client must stay on loopback.
  const std::string config = read_text(options.cyclone_config);
  const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(options.domain_id), config.c_str());
  if (domain < 0) {
    std::cerr << "semmap_cyclone_client: cannot create domain " << options.domain_id << " with "
              << options.cyclone_config << ": " << dds_strretcode(domain) << "\n";
    return 2;
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), nullptr, nullptr);
  if (participant < 0) {
    std::cerr << "semmap_cyclone_client: cannot create a participant: " << dds_strretcode(participant) << "\n";
    dds_delete(domain);
    return 2;
  }
  // From here on (configuration read, tracing set up), Cyclone's log also comes to us. Before,
  // its default sink prints configuration errors.
  CycloneLog cyclone_log;
  for (const TopicState& t : topics) cyclone_log.topic_names.push_back(t.name);
  dds_set_log_sink(&CycloneLog::sink, &cyclone_log);
  // Restores Cyclone's own sink however run() ends, before cyclone_log goes.
  const std::unique_ptr<void, void (*)(void*)> restore_sink(&cyclone_log, [](void*) { dds_set_log_sink(nullptr, nullptr); });

  // The `map` profile of config/dds/semmap_profiles.xml, reader side.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  for (TopicState& t : topics) {
    const dds_entity_t topic = dds_create_topic(participant, t.descriptor, t.name.c_str(), nullptr, nullptr);
    t.reader = topic < 0 ? topic : dds_create_reader(participant, topic, qos, nullptr);
    if (t.reader < 0) {
      std::cerr << "semmap_cyclone_client: cannot read " << t.name << ": " << dds_strretcode(t.reader) << "\n";
      dds_delete_qos(qos);
      dds_delete(domain);
      return 2;
    }
  }
  dds_delete_qos(qos);
  // Every writer discovered, with its topic and type name: a writer of one of our topics whose
  // type name differs cannot match, and this is the only place that says so.
  const dds_entity_t publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);

  constexpr std::size_t kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  double last_change_s = 0.0;
  bool complete = false;
  while (true) {
    if (publications > 0) {
      samples[0] = nullptr;
      const dds_return_t n = dds_take(publications, samples, infos, kBatch, kBatch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        for (TopicState& t : topics) {
          if (endpoint->topic_name != t.name || std::string(endpoint->type_name) == t.descriptor->m_typename) continue;
          if (t.other_type_names.insert(endpoint->type_name).second) {
            std::cerr << "semmap_cyclone_client: " << t.name << ": a writer publishes type '" << endpoint->type_name
                      << "', this client reads '" << t.descriptor->m_typename << "': they cannot match\n";
          }
        }
      }
      if (n > 0) dds_return_loan(publications, samples, n);
    }
    for (TopicState& t : topics) {
      dds_subscription_matched_status_t matched;
      if (dds_get_subscription_matched_status(t.reader, &matched) == DDS_RETCODE_OK) {
        t.matched_writers = matched.current_count;
        if (t.matched_writers > 0 && !t.first_matched_s) t.first_matched_s = seconds_since_start();
      }
      {
        std::lock_guard<std::mutex> lock(cyclone_log.mutex);
        t.undeserialisable = cyclone_log.undeserialisable[t.name];
      }
      dds_requested_incompatible_qos_status_t incompatible;
      if (dds_get_requested_incompatible_qos_status(t.reader, &incompatible) == DDS_RETCODE_OK &&
          incompatible.total_count_change > 0) {
        t.incompatible_qos = incompatible.total_count;
        t.last_incompatible_policy = incompatible.last_policy_id;
        std::cerr << "semmap_cyclone_client: " << t.name << ": a writer's QoS is incompatible ("
                  << policy_name(incompatible.last_policy_id) << ")\n";
      }
      samples[0] = nullptr;
      const dds_return_t n = dds_take(t.reader, samples, infos, kBatch, kBatch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        ++t.samples;
        const std::string robot = t.robot_of_sample(samples[i]);
        t.robots.insert(robot);
        if (robot != options.robot_id) continue;
        try {
          t.on_robot_sample(samples[i], t);
        } catch (const std::exception& e) {
          t.conversion_error = e.what();
          std::cerr << "semmap_cyclone_client: " << t.name << ": " << e.what() << "\n";
          continue;
        }
        last_change_s = seconds_since_start();
        if (!t.first_sample_s) t.first_sample_s = last_change_s;
        std::cerr << "semmap_cyclone_client: " << t.name << ": " << robot << " v" << t.latest.value("version", 0)
                  << " at " << last_change_s << " s\n";
      }
      if (n > 0) dds_return_loan(t.reader, samples, n);
    }
    bool have_all = true;
    for (const std::string& name : options.require) {
      for (const TopicState& t : topics) have_all = have_all && (t.name != name || t.first_sample_s.has_value());
    }
    const double now_s = seconds_since_start();
    if (have_all && now_s - last_change_s >= options.quiet_s) {
      complete = true;
      break;
    }
    if (now_s >= options.timeout_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  std::filesystem::create_directories(options.out_dir);
  nlohmann::json out = {{"robot_id", options.robot_id},
                        {"domain_id", options.domain_id},
                        {"complete", complete},
                        {"elapsed_s", seconds_since_start()},
                        {"topics", nlohmann::json::object()}};
  bool type_mismatch = false;
  for (TopicState& t : topics) {
    nlohmann::json j = {{"type_name", t.descriptor->m_typename},
                        {"matched_writers", t.matched_writers},
                        {"samples", t.samples},
                        {"robots", t.robots}};
    if (t.first_sample_s) {
      j["first_sample_s"] = *t.first_sample_s;
      j["latest"] = t.latest;
      if (t.write_files) t.write_files(options.out_dir);
    } else {
      const double elapsed_s = seconds_since_start();
      j["problem"] = problem_of(t, options, elapsed_s);
      j["undeserialisable_samples"] = t.undeserialisable;
      type_mismatch = type_mismatch || !t.other_type_names.empty() || t.undeserialisable > 0 ||
                      (t.matched_writers > 0 && t.samples == 0 &&
                       elapsed_s - t.first_matched_s.value_or(elapsed_s) >= kMatchedLongEnough_s);
      std::cerr << "semmap_cyclone_client: " << t.name << ": nothing from " << options.robot_id << " in "
                << options.timeout_s << " s: " << j["problem"].get<std::string>() << "\n";
    }
    out["topics"][t.name] = j;
  }
  std::ofstream(options.out_dir + "/summary.json") << out.dump(1) << "\n";
  dds_delete(domain);
  if (complete) return 0;
  return type_mismatch ? 3 : 1;
}

}  // namespace
}  // namespace semmap::interop

int main(int argc, char** argv) {
  using semmap::interop::ClientOptions;
  ClientOptions options;
  if (const char* domain = std::getenv("SEMMAP_DOMAIN_ID")) options.domain_id = std::atoi(domain);
  const std::vector<std::string> all = {"semmap/occupancy", "semmap/decluttered", "semmap/pick_slots",
                                        "semmap/storage",   "semmap/flow",        "semmap/places"};
  options.topics = all;
  CLI::App app{"Reads semmap's map topics with Cyclone DDS and writes what arrived (see the file's header)."};
  app.add_option("--domain", options.domain_id, "DDS domain (default $SEMMAP_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--robot-id", options.robot_id, "instance (robot_id) to collect")->capture_default_str();
  app.add_option("--topics", options.topics, "topics to read")->check(CLI::IsMember(all))->delimiter(',');
  app.add_option("--require", options.require, "topics that must arrive (default: all read)")
      ->check(CLI::IsMember(all))
      ->delimiter(',');
  app.add_option("--timeout-s", options.timeout_s, "s to wait for the required topics")->check(CLI::PositiveNumber);
  app.add_option("--quiet-s", options.quiet_s, "s without news before the latest counts as final")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--out-dir", options.out_dir, "output directory")->required();
  app.add_option("--cyclone-config", options.cyclone_config, "Cyclone DDS XML configuration")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (const std::string& name : options.require) {
    if (std::find(options.topics.begin(), options.topics.end(), name) == options.topics.end()) {
      std::cerr << "semmap_cyclone_client: --require " << name << " is not among --topics\n";
      return 2;
    }
  }
  if (options.require.empty()) options.require = options.topics;
  try {
    return semmap::interop::run(options);
  } catch (const std::exception& e) {
    std::cerr << "semmap_cyclone_client: " << e.what() << "\n";
    return 2;
  }
}
