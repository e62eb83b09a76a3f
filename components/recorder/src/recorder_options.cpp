#include "semmap/recorder/recorder_options.hpp"

namespace semmap::recorder {

std::optional<OptionError> RecorderOptions::Validate() const {
  if (out_dir.empty()) return OptionError{"out_dir", "must not be empty"};
  if (topics.empty()) return OptionError{"topics", "name at least one topic to record"};
  for (const RecordedTopic& t : topics) {
    if (!t.qos.empty() && t.qos != "stream" && t.qos != "lossless" && t.qos != "map") {
      return OptionError{"topics", "qos of " + t.topic + " must be stream, lossless or map (got " + t.qos + ")"};
    }
  }
  return std::nullopt;
}

RecorderOptions read_recorder_options(const config::Node& params) {
  RecorderOptions o;
  o.out_dir = params.resolve_path(params.required<std::string>("out_dir"));
  o.all_robots = params.optional("all_robots", o.all_robots);
  o.replace_previous = params.optional("replace_previous", o.replace_previous);
  for (const config::Node& t : params.required_children("topics")) {
    RecordedTopic topic;
    topic.topic = t.required<std::string>("topic");
    topic.qos = t.optional<std::string>("qos", "");
    topic.write_clouds = t.optional("write_clouds", topic.write_clouds);
    o.topics.push_back(topic);
  }
  params.check(o.Validate());
  return o;
}

}  // namespace semmap::recorder
