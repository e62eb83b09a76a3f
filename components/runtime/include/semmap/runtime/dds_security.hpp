#pragma once
// DDS Security for a participant: the six files Fast DDS's builtin plugins need (PKI-DH
// authentication, Access-Permissions access control, AES-GCM-GMAC encryption). scripts/make_security.sh
// makes a test set; docs/dds.md "Security" explains them.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semmap/core/options.hpp"

namespace semmap::runtime {

struct DdsSecurity {
  std::string identity_ca;           // PEM: the CA that signed every participant's identity certificate
  std::string identity_certificate;  // PEM: this participant's certificate (its subject is its name in permissions)
  std::string private_key;           // PEM: this participant's private key
  std::string permissions_ca;        // PEM: the CA that signed the governance and permissions documents
  std::string governance;            // S/MIME-signed governance: which topics are protected, and how
  std::string permissions;           // S/MIME-signed permissions: what this participant may publish / subscribe

  // Security is on when any file is set; then all six must be.
  bool enabled() const;
  // The files scripts/make_security.sh writes for participant `identity` under `dir`.
  static DdsSecurity from_dir(const std::string& dir, const std::string& identity);
  // When enabled: the first file that is not set or not a readable regular file, naming the field
  // (identity_ca, ...) and the path.
  std::optional<OptionError> Validate() const;
  // (field, path) of the six files, in the order above.
  std::vector<std::pair<std::string, std::string>> files() const;
  // The Fast DDS participant properties (dds.sec.*) that switch the three builtin plugins on with
  // these files (absolute file: URIs). Empty when not enabled.
  std::vector<std::pair<std::string, std::string>> fastdds_properties() const;
};

}  // namespace semmap::runtime
