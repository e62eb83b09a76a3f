#include "semmap/runtime/dds_config.hpp"

namespace semmap::runtime {
namespace {

// dir + identity give the layout of scripts/make_security.sh; an explicit file key overrides one file.
DdsSecurity read_security(const config::Node& node) {
  DdsSecurity security;
  const bool has_dir = node.has("dir");
  if (has_dir != node.has("identity")) {
    node.fail(has_dir ? "identity" : "dir", "dir and identity go together (the files of IDENTITY under DIR)");
  }
  if (has_dir) {
    const std::string identity = node.required<std::string>("identity");
    if (identity.empty() || identity.find('/') != std::string::npos) {
      node.fail("identity", "must be a participant name without '/' (got '" + identity + "')");
    }
    security = DdsSecurity::from_dir(node.resolve_path(node.required<std::string>("dir")), identity);
  }
  std::string* const fields[] = {&security.identity_ca,    &security.identity_certificate, &security.private_key,
                                 &security.permissions_ca, &security.governance,           &security.permissions};
  const auto names = security.files();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (node.has(names[i].first)) *fields[i] = node.resolve_path(node.required<std::string>(names[i].first));
  }
  if (!security.enabled()) node.fail("dir", "security needs dir + identity, or the six files");
  if (auto error = security.Validate()) node.fail(error->field, error->rule);
  return security;
}

}  // namespace

DdsSettings read_dds_settings(const config::Node& node) {
  DdsSettings dds;
  dds.domain_id = node.optional("domain_id", dds.domain_id);
  dds.participant_profile = node.optional("profile", dds.participant_profile);
  if (node.has("profiles_file")) dds.profiles_file = node.resolve_path(node.required<std::string>("profiles_file"));
  dds.peers = node.optional_list<std::string>("peers", {});
  dds.interfaces = node.optional_list<std::string>("interfaces", {});
  if (auto security = node.optional_child("security")) dds.security = read_security(*security);
  if (auto error = dds.Validate()) node.fail(error->field == "participant_profile" ? "profile" : error->field, error->rule);
  return dds;
}

}  // namespace semmap::runtime
