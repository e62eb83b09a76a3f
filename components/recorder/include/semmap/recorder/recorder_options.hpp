#pragma once
// What the recorder writes, and where.

#include <optional>
#include <string>
#include <vector>

#include "semmap/core/config.hpp"
#include "semmap/core/options.hpp"

namespace semmap::recorder {

struct RecordedTopic {
  std::string topic;        // DDS topic name, e.g. semmap/scans
  std::string qos;          // endpoint profile; empty: the topic's own
  bool write_clouds = true; // point-cloud topics: one PCD per cloud (false: index.csv only)
};

struct RecorderOptions {
  std::string out_dir;                // outputs go to out_dir/<robot_id>/...
  bool all_robots = false;            // record every robot, not only the component's own
  bool replace_previous = false;      // an earlier recording in out_dir is replaced (else refused)
  std::vector<RecordedTopic> topics;  // at least one

  std::optional<OptionError> Validate() const;
};

RecorderOptions read_recorder_options(const config::Node& params);

}  // namespace semmap::recorder
