#include "semmap/runtime/dds_security.hpp"

#include <filesystem>
#include <fstream>

namespace semmap::runtime {

bool DdsSecurity::enabled() const {
  for (const auto& [field, path] : files()) {
    if (!path.empty()) return true;
  }
  return false;
}

DdsSecurity DdsSecurity::from_dir(const std::string& dir, const std::string& identity) {
  const std::filesystem::path root(dir);
  const std::filesystem::path own = root / identity;
  DdsSecurity s;
  s.identity_ca = (root / "ca.pem").string();
  s.permissions_ca = s.identity_ca;  // one test CA plays both roles
  s.governance = (root / "governance.p7s").string();
  s.identity_certificate = (own / "cert.pem").string();
  s.private_key = (own / "key.pem").string();
  s.permissions = (own / "permissions.p7s").string();
  return s;
}

std::vector<std::pair<std::string, std::string>> DdsSecurity::files() const {
  return {{"identity_ca", identity_ca},       {"identity_certificate", identity_certificate},
          {"private_key", private_key},       {"permissions_ca", permissions_ca},
          {"governance", governance},         {"permissions", permissions}};
}

std::optional<OptionError> DdsSecurity::Validate() const {
  if (!enabled()) return std::nullopt;
  for (const auto& [field, path] : files()) {
    if (path.empty()) return OptionError{field, "not set (security needs all six files; see docs/dds.md)"};
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      return OptionError{field, path + ": no such file (make test credentials with scripts/make_security.sh)"};
    }
    if (!std::ifstream(path).good()) return OptionError{field, path + ": cannot be read"};
  }
  return std::nullopt;
}

std::vector<std::pair<std::string, std::string>> DdsSecurity::fastdds_properties() const {
  if (!enabled()) return {};
  // Fast DDS resolves a relative file: URI against the working directory; ours are absolute.
  auto uri = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", uri(identity_ca)},
          {auth + "identity_certificate", uri(identity_certificate)},
          {auth + "private_key", uri(private_key)},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", uri(permissions_ca)},
          {access + "governance", uri(governance)},
          {access + "permissions", uri(permissions)},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

}  // namespace semmap::runtime
