#pragma once
// Reads the `dds:` section of a YAML config (the launcher's, or a tool's) into DdsSettings.

#include "semmap/core/config.hpp"
#include "semmap/runtime/dds_settings.hpp"

namespace semmap::runtime {

// Keys: domain_id, profile, profiles_file, peers, interfaces, and an optional security mapping
// (dir, identity, identity_ca, identity_certificate, private_key, permissions_ca, governance,
// permissions; see docs/configuration.md). Paths are relative to the config file. Throws
// config::ConfigError naming the key (and, for security, the missing file).
DdsSettings read_dds_settings(const config::Node& dds);

}  // namespace semmap::runtime
