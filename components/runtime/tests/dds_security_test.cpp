#include "semmap/runtime/dds_security.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "semmap/core/config.hpp"
#include "semmap/runtime/dds_config.hpp"
#include "semmap/runtime/dds_settings.hpp"

namespace semmap::runtime {
namespace {

// A directory laid out like scripts/make_security.sh's output, with placeholder files (the
// settings check presence; Fast DDS checks content when a participant is created).
std::string fake_credentials(const std::string& identity) {
  const auto dir = std::filesystem::temp_directory_path() / ("semmap_dds_security_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / identity);
  for (const char* name : {"ca.pem", "governance.p7s"}) std::ofstream(dir / name) << "x";
  for (const char* name : {"cert.pem", "key.pem", "permissions.p7s"}) std::ofstream(dir / identity / name) << "x";
  return dir.string();
}

TEST(DdsSecurity, OffByDefault) {
  DdsSettings settings;
  EXPECT_FALSE(settings.security.enabled());
  EXPECT_FALSE(settings.Validate().has_value());
  EXPECT_TRUE(settings.security.fastdds_properties().empty());
}

TEST(DdsSecurity, FromDirUsesTheScriptsLayoutAndSetsThePluginProperties) {
  const std::string dir = fake_credentials("robot1");
  const DdsSecurity security = DdsSecurity::from_dir(dir, "robot1");
  EXPECT_EQ(security.identity_certificate, dir + "/robot1/cert.pem");
  EXPECT_EQ(security.permissions_ca, dir + "/ca.pem");
  EXPECT_FALSE(security.Validate().has_value());
  const auto properties = security.fastdds_properties();
  auto value_of = [&](const std::string& key) {
    for (const auto& [k, v] : properties) {
      if (k == key) return v;
    }
    return std::string("(absent)");
  };
  EXPECT_EQ(value_of("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(value_of("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(value_of("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  EXPECT_EQ(value_of("dds.sec.auth.builtin.PKI-DH.private_key"), "file://" + dir + "/robot1/key.pem");
  EXPECT_EQ(value_of("dds.sec.access.builtin.Access-Permissions.permissions"),
            "file://" + dir + "/robot1/permissions.p7s");
  std::filesystem::remove_all(dir);
}

TEST(DdsSecurity, AMissingOrUnsetFileIsNamed) {
  const std::string dir = fake_credentials("robot1");
  DdsSettings settings;
  settings.security = DdsSecurity::from_dir(dir, "robot2");  // no such identity
  ASSERT_TRUE(settings.Validate().has_value());
  EXPECT_EQ(settings.Validate()->field, "security.identity_certificate");
  EXPECT_NE(settings.Validate()->rule.find(dir + "/robot2/cert.pem: no such file"), std::string::npos);
  settings.security = DdsSecurity::from_dir(dir, "robot1");
  settings.security.governance.clear();
  EXPECT_EQ(settings.Validate()->field, "security.governance");
  std::filesystem::remove_all(dir);
}

TEST(DdsConfig, SecurityBlockIsStrictAndExplicitFilesOverrideTheDir) {
  const std::string dir = fake_credentials("fleet");
  std::ofstream(dir + "/other_governance.p7s") << "x";
  auto parse = [](const std::string& yaml) {
    const auto root = config::Node::from_string(yaml, "test.yaml");
    DdsSettings settings = read_dds_settings(root.required_child("dds"));
    root.check_all_keys_used();
    return settings;
  };
  const DdsSettings ok = parse("dds:\n  security: {dir: " + dir + ", identity: fleet, governance: " + dir +
                               "/other_governance.p7s}\n");
  EXPECT_EQ(ok.security.governance, dir + "/other_governance.p7s");
  EXPECT_EQ(ok.security.private_key, dir + "/fleet/key.pem");
  EXPECT_EQ(ok.participant_profile, "semmap_local");  // security does not change the transports

  auto error_of = [&](const std::string& yaml) {
    try {
      parse(yaml);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("dds:\n  security: {dir: " + dir + "}\n").find("dds.security.identity"), std::string::npos);
  EXPECT_NE(error_of("dds:\n  security: {dir: " + dir + ", identity: robot9}\n")
                .find("dds.security.identity_certificate: " + dir + "/robot9/cert.pem: no such file"),
            std::string::npos);
  EXPECT_NE(error_of("dds:\n  security: {dir: " + dir + ", identity: fleet, keyfile: x}\n")
                .find("dds.security.keyfile"),
            std::string::npos);
  EXPECT_NE(error_of("dds:\n  security: {}\n").find("dds.security.dir"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::runtime
