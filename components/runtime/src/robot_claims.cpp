#include "semmap/runtime/robot_claims.hpp"

#include <semmap/msg/RobotClaimPubSubTypes.h>
#include <unistd.h>

#include <chrono>
#include <tuple>

#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::runtime {

namespace {
const TopicSpec kRobotClaims{"semmap/robot_claims", "map"};

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}
}  // namespace

std::string Claimant::id() const { return host + ":" + std::to_string(pid) + ":" + std::to_string(started_ns); }

std::string Claimant::describe() const {
  return "host " + printable(host, 64) + ", pid " + std::to_string(pid) + ", config " + printable(config, 200);
}

Claimant Claimant::self(const std::string& config) {
  Claimant c;
  c.host = host_name();
  c.pid = ::getpid();
  c.config = config;
  c.started_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::system_clock::now().time_since_epoch()).count();
  return c;
}

struct RobotClaims::Impl {
  Claimant self;
  std::set<ClaimedComponent> components;
  OnConflict on_conflict;
  std::mutex mutex;
  std::set<std::string> reported;  // robot_id + claimant already reported
  std::unique_ptr<Writer<msg::RobotClaimPubSubType>> writer;
  std::unique_ptr<Reader<msg::RobotClaimPubSubType>> reader;

  void on_claim(const msg::RobotClaim& m) {
    const ClaimedComponent claimed{m.robot_id(), m.component_name()};
    if (m.claimant() == self.id() || !components.count(claimed)) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!reported.insert(claimed.full_name() + '\n' + m.claimant()).second) return;
    }
    ClaimConflict conflict;
    conflict.component = claimed;
    conflict.other.host = m.host();
    conflict.other.pid = m.pid();
    conflict.other.config = m.config();
    conflict.other.started_ns = m.started_ns();
    // Later start refuses; a tie (same ns) is broken by the claimant id, so exactly one refuses.
    const std::string self_id = self.id();
    conflict.we_started_later =
        std::make_tuple(self.started_ns, self_id) > std::make_tuple(static_cast<std::int64_t>(m.started_ns()), m.claimant());
    on_conflict(conflict);
  }
};

RobotClaims::RobotClaims(std::shared_ptr<Participant> participant, const std::vector<ClaimedComponent>& components,
                         Claimant self, OnConflict on_conflict)
    : impl_(std::make_unique<Impl>()) {
  impl_->self = std::move(self);
  impl_->components.insert(components.begin(), components.end());
  impl_->on_conflict = std::move(on_conflict);
  impl_->reader = std::make_unique<Reader<msg::RobotClaimPubSubType>>(
      participant, kRobotClaims, [impl = impl_.get()](const msg::RobotClaim& m) { impl->on_claim(m); });
  impl_->writer = std::make_unique<Writer<msg::RobotClaimPubSubType>>(participant, kRobotClaims);
  for (const ClaimedComponent& component : impl_->components) {
    msg::RobotClaim claim;
    claim.robot_id(component.robot_id);
    claim.component_name(component.name);
    claim.claimant(impl_->self.id());
    claim.host(impl_->self.host);
    claim.pid(static_cast<std::int32_t>(impl_->self.pid));
    claim.config(impl_->self.config);
    claim.started_ns(impl_->self.started_ns);
    impl_->writer->write(claim);
  }
}

RobotClaims::~RobotClaims() {
  if (!impl_) return;
  impl_->reader.reset();  // no callback runs once the rest goes
  impl_->writer.reset();
}

}  // namespace semmap::runtime
