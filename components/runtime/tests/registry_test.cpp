#include "semmap/runtime/registry.hpp"

#include <gtest/gtest.h>

namespace semmap::runtime {
namespace {

class NullComponent : public Component {
 public:
  void configure(const config::Node&) override {}
  void start(ComponentContext&) override {}
  void stop() override {}
};

TEST(Registry, CreatesByTypeName) {
  ComponentRegistry registry;
  registry.add("null", "does nothing", [] { return std::make_unique<NullComponent>(); });
  EXPECT_TRUE(registry.contains("null"));
  EXPECT_NE(registry.create("null"), nullptr);
  EXPECT_EQ(registry.description("null"), "does nothing");
}

TEST(Registry, UnknownTypeListsTheKnownOnes) {
  ComponentRegistry registry;
  registry.add("player", "", [] { return std::make_unique<NullComponent>(); });
  registry.add("recorder", "", [] { return std::make_unique<NullComponent>(); });
  try {
    registry.create("plyer");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown component type 'plyer' (known types: player, recorder)");
  }
}

TEST(Registry, DuplicateRegistrationIsAnError) {
  ComponentRegistry registry;
  registry.add("a", "", [] { return std::make_unique<NullComponent>(); });
  EXPECT_THROW(registry.add("a", "", [] { return std::make_unique<NullComponent>(); }), std::logic_error);
}

}  // namespace
}  // namespace semmap::runtime
