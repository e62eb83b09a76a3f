#include "semmap/runtime/dds_settings.hpp"

#include <arpa/inet.h>

#include <cstdlib>
#include <stdexcept>

namespace semmap::runtime {
namespace {

bool is_ipv4(const std::string& text) {
  in_addr address{};
  return inet_pton(AF_INET, text.c_str(), &address) == 1;
}

}  // namespace

std::optional<OptionError> DdsSettings::Validate() const {
  if (auto e = require_in_range("domain_id", domain_id, 0, 232)) return e;
  static const char* const kProfiles[] = {"semmap_local", "semmap_udp_loopback", "semmap_network"};
  bool known = false;
  for (const char* p : kProfiles) known = known || participant_profile == p;
  if (!known && profiles_file.empty()) {
    return OptionError{"participant_profile", "unknown profile '" + participant_profile +
                                                  "' (semmap_local, semmap_udp_loopback, "
                                                  "semmap_network, or name a profiles_file that defines it)"};
  }
  for (const std::string& peer : peers) {
    if (!is_ipv4(peer)) return OptionError{"peers", "'" + peer + "' is not an IPv4 address"};
  }
  for (const std::string& address : interfaces) {
    if (!is_ipv4(address)) return OptionError{"interfaces", "'" + address + "' is not an IPv4 address"};
  }
  if ((!peers.empty() || !interfaces.empty()) && participant_profile != "semmap_network") {
    return OptionError{"peers", "peers and interfaces apply to the semmap_network profile only"};
  }
  if (auto error = security.Validate()) return OptionError{"security." + error->field, error->rule};
  return std::nullopt;
}

int effective_domain_id(const DdsSettings& settings) {
  const char* env = std::getenv(kDomainIdEnv);
  if (env == nullptr || *env == '\0') return settings.domain_id;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > 232) {
    throw std::invalid_argument(std::string(kDomainIdEnv) + "='" + env + "': must be an integer in [0, 232]");
  }
  return static_cast<int>(value);
}

}  // namespace semmap::runtime
