#pragma once
// Which DDS domain and profile a process's participants use.

#include <optional>
#include <string>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/runtime/dds_security.hpp"

namespace semmap::runtime {

// The environment variable that overrides the configured domain id, so tests (and users running
// several systems side by side) get distinct domains without editing configs.
inline constexpr const char* kDomainIdEnv = "SEMMAP_DOMAIN_ID";

// Validate() reports a security problem as field "security.<file field>".
struct DdsSettings {
  int domain_id = 0;                               // DDS domain, 0..232
  std::string profiles_file;                       // Fast DDS XML; empty: the embedded config/dds/semmap_profiles.xml
  std::string participant_profile = "semmap_local";  // see config/dds/semmap_profiles.xml
  std::vector<std::string> peers;                  // semmap_network only: IPv4 addresses of the other hosts
  std::vector<std::string> interfaces;             // semmap_network only: local IPv4 addresses to use (empty: all)
  DdsSecurity security;                            // DDS Security on every participant; off when no file is set

  std::optional<OptionError> Validate() const;
};

// The domain id to use: $SEMMAP_DOMAIN_ID when set (and valid), else settings.domain_id.
// Throws std::invalid_argument naming the variable when it is set to something that is not 0..232.
int effective_domain_id(const DdsSettings& settings);

}  // namespace semmap::runtime
