#include <gtest/gtest.h>

#include "semmap/core/config.hpp"
#include "semmap/shelves/site_profile.hpp"
#include "test_files.hpp"

namespace semmap::shelves {
namespace {

TEST(SiteProfile, ReadsTheShippedProfilesWithTheSeedsParameters) {
  const SiteProfile orkla = read_site_profile(std::string(SEMMAP_SOURCE_DIR) + "/config/sites/orkla.yaml");
  EXPECT_EQ(orkla.name, "orkla");
  EXPECT_EQ(orkla.options.aisle_width_m, 4.5);
  EXPECT_EQ(orkla.options.poles.shape.radius_m, 0.35);
  EXPECT_EQ(orkla.options.poles.min_pole_points, 5);
  EXPECT_EQ(orkla.options.poles.shape.line_threshold, 0.75);  // not the seed's 0.25: see the profile
  EXPECT_EQ(orkla.options.pallet_along_m, 0.8);
  EXPECT_EQ(orkla.options.pallet_depth_m, 1.2);
  const SiteProfile coop = read_site_profile(std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml");
  EXPECT_EQ(coop.options.aisle_width_m, 2.2);
  EXPECT_EQ(coop.options.poles.shape.line_threshold, 0.75);
}

TEST(SiteProfile, LeavesAisleWidthAndSpacingToTheDataWhenLeftOut) {
  const SiteProfile site = read_site_profile(write_test_file("minimal.yaml", "name: x\npallet: {along_m: 1.0, depth_m: 1.2}\n"));
  EXPECT_FALSE(site.options.aisle_width_m);
  EXPECT_FALSE(site.options.pole_spacing_m);
  EXPECT_EQ(site.options.pallet_along_m, 1.0);
}

TEST(SiteProfile, RefusesANegativeOrMissingWidthNamingTheKey) {
  const auto message = [](const std::string& name, const std::string& text) {
    try {
      read_site_profile(write_test_file(name, text));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string negative = message("neg.yaml", "name: x\npallet: {along_m: 0.8, depth_m: 1.2}\naisle_width_m: -2\n");
  EXPECT_NE(negative.find("neg.yaml"), std::string::npos) << negative;
  EXPECT_NE(negative.find("aisle_width_m"), std::string::npos) << negative;
  const std::string missing = message("missing.yaml", "name: x\npallet: {depth_m: 1.2}\n");
  EXPECT_NE(missing.find("along_m"), std::string::npos) << missing;
  const std::string pallet = message("nopallet.yaml", "name: x\n");
  EXPECT_NE(pallet.find("pallet"), std::string::npos) << pallet;
  const std::string typo = message("typo.yaml", "name: x\npallet: {along_m: 0.8, depth_m: 1.2}\nradius: 0.3\n");
  EXPECT_NE(typo.find("radius"), std::string::npos) << typo;
}

}  // namespace
}  // namespace semmap::shelves
