#include "semmap/runtime/dds_settings.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

namespace semmap::runtime {
namespace {

TEST(DdsSettings, DefaultsAreValidAndLocal) {
  DdsSettings settings;
  EXPECT_FALSE(settings.Validate().has_value());
  EXPECT_EQ(settings.participant_profile, "semmap_local");
}

TEST(DdsSettings, RulesNameTheField) {
  DdsSettings settings;
  settings.domain_id = 233;
  EXPECT_EQ(settings.Validate()->field, "domain_id");
  settings = {};
  settings.participant_profile = "fast_default";
  EXPECT_EQ(settings.Validate()->field, "participant_profile");
  settings = {};
  settings.peers = {"10.0.0.1"};
  EXPECT_EQ(settings.Validate()->rule, "peers and interfaces apply to the semmap_network profile only");
  settings.participant_profile = "semmap_network";
  EXPECT_FALSE(settings.Validate().has_value());
  settings.peers = {"robot.local"};
  EXPECT_EQ(settings.Validate()->rule, "'robot.local' is not an IPv4 address");
}

TEST(DdsSettings, EnvironmentOverridesTheDomain) {
  DdsSettings settings;
  settings.domain_id = 5;
  const char* saved = std::getenv(kDomainIdEnv);
  const std::string saved_value = saved ? saved : "";
  setenv(kDomainIdEnv, "17", 1);
  EXPECT_EQ(effective_domain_id(settings), 17);
  setenv(kDomainIdEnv, "300", 1);
  EXPECT_THROW(effective_domain_id(settings), std::invalid_argument);
  unsetenv(kDomainIdEnv);
  EXPECT_EQ(effective_domain_id(settings), 5);
  if (saved) setenv(kDomainIdEnv, saved_value.c_str(), 1);
}

}  // namespace
}  // namespace semmap::runtime
