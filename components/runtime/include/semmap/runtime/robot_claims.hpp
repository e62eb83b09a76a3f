#pragma once
// One launcher per component of a robot on a domain. Each launcher announces the components it
// runs (robot id and name) on semmap/robot_claims and watches the others' announcements: when two
// claim one component, the one that started later is told to refuse (its samples would
// interleave with the first's under one robot id in every reader), the earlier one to warn. Both
// learn the other's host, pid and config. Different components of one robot in different
// launchers (a sensor host and a compute host) are no conflict.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "semmap/runtime/participant.hpp"

namespace semmap::runtime {

struct Claimant {
  std::string host;
  std::int64_t pid = 0;
  std::string config;
  std::int64_t started_ns = 0;

  // host:pid:started_ns, unique per launcher run.
  std::string id() const;
  // "host H, pid P, config C".
  std::string describe() const;
  // This process, now.
  static Claimant self(const std::string& config);
};

struct ClaimedComponent {
  std::string robot_id;
  std::string name;
  std::string full_name() const { return robot_id + "/" + name; }
  bool operator<(const ClaimedComponent& o) const { return std::tie(robot_id, name) < std::tie(o.robot_id, o.name); }
};

struct ClaimConflict {
  ClaimedComponent component;
  Claimant other;
  bool we_started_later = false;  // true: this launcher must refuse
};

class RobotClaims {
 public:
  using OnConflict = std::function<void(const ClaimConflict&)>;

  // Publishes a claim for every component, then calls on_conflict (on a DDS thread) once per
  // other claimant and component it shares with this one.
  RobotClaims(std::shared_ptr<Participant> participant, const std::vector<ClaimedComponent>& components,
              Claimant self, OnConflict on_conflict);
  ~RobotClaims();
  RobotClaims(const RobotClaims&) = delete;
  RobotClaims& operator=(const RobotClaims&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semmap::runtime
