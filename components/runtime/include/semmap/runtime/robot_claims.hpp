#pragma once
// One launcher per robot id on a domain. Each launcher announces the robot ids it runs on
// semmap/robot_claims and watches the others' announcements: when two claim one id, the one that
// started later is told to refuse (its data would interleave with the first's in every reader),
// the earlier one is told to warn. Both learn the other's host, pid and config.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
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

struct ClaimConflict {
  std::string robot_id;
  Claimant other;
  bool we_started_later = false;  // true: this launcher must refuse
};

class RobotClaims {
 public:
  using OnConflict = std::function<void(const ClaimConflict&)>;

  // Publishes a claim for every robot id, then calls on_conflict (on a DDS thread) once per other
  // claimant and robot id it shares with this one.
  RobotClaims(std::shared_ptr<Participant> participant, const std::vector<std::string>& robot_ids, Claimant self,
              OnConflict on_conflict);
  ~RobotClaims();
  RobotClaims(const RobotClaims&) = delete;
  RobotClaims& operator=(const RobotClaims&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semmap::runtime
