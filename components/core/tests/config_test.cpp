#include "semmap/core/config.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace semmap::config {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsTypedValuesAndDefaults) {
  Node root = Node::from_string("rate_hz: 2.5\ncount: 3\nname: r1\nflag: true\nlist: [1, 2]\n", "test.yaml");
  EXPECT_DOUBLE_EQ(root.required<double>("rate_hz"), 2.5);
  EXPECT_EQ(root.required<int>("count"), 3);
  EXPECT_EQ(root.required<std::string>("name"), "r1");
  EXPECT_TRUE(root.required<bool>("flag"));
  EXPECT_EQ(root.required_list<int>("list"), (std::vector<int>{1, 2}));
  EXPECT_EQ(root.optional<int>("absent", 7), 7);
  EXPECT_NO_THROW(root.check_all_keys_used());
}

TEST(Config, UnknownKeyIsNamedWithPathLineAndKnownKeys) {
  Node root = Node::from_string("robots:\n  - id: r1\n    rate: 3\n", "demo.yaml");
  auto robots = root.required_children("robots");
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].required<std::string>("id"), "r1");
  robots[0].optional<double>("rate_hz", 1.0);
  EXPECT_EQ(error_of([&] { root.check_all_keys_used(); }),
            "demo.yaml:3: robots[0].rate: unknown key (expected one of: id rate_hz)");
}

TEST(Config, MissingRequiredKeyIsNamed) {
  Node root = Node::from_string("dds:\n  domain_id: 3\n", "c.yaml");
  Node dds = root.required_child("dds");
  EXPECT_EQ(error_of([&] { dds.required<std::string>("profile"); }),
            "c.yaml:2: dds.profile: missing required key (a string)");
  EXPECT_EQ(error_of([&] { root.required_child("robots"); }), "c.yaml:1: robots: missing required section (a mapping)");
}

TEST(Config, WrongTypesAreRejectedNotConverted) {
  Node root = Node::from_string("a: 1.5\nb: -2\nc: yes\nd: [1]\ne: nan\nf: 3x\n", "t.yaml");
  EXPECT_EQ(error_of([&] { root.required<int>("a"); }), "t.yaml:1: a: expected an integer, got '1.5'");
  EXPECT_EQ(error_of([&] { root.required<std::uint32_t>("b"); }), "t.yaml:2: b: expected a non-negative integer, got '-2'");
  EXPECT_EQ(error_of([&] { root.required<bool>("c"); }), "t.yaml:3: c: expected true or false, got 'yes'");
  EXPECT_EQ(error_of([&] { root.required<double>("d"); }), "t.yaml:4: d: expected a number, got a list");
  EXPECT_NE(error_of([&] { root.required<double>("e"); }), "");
  EXPECT_EQ(error_of([&] { root.required<double>("f"); }), "t.yaml:6: f: expected a number, got '3x'");
}

TEST(Config, OptionErrorsNameTheField) {
  Node root = Node::from_string("params:\n  rate_hz: -1\n", "p.yaml");
  Node params = root.required_child("params");
  double rate = params.required<double>("rate_hz");
  EXPECT_EQ(error_of([&] { params.check(require_positive("rate_hz", rate)); }),
            "p.yaml:2: params.rate_hz: must be > 0 (got -1)");
}

TEST(Config, BadDocumentsNameTheFile) {
  EXPECT_EQ(error_of([] { Node::load_file("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot read the config file");
  EXPECT_NE(error_of([] { Node::from_string("a: [1, 2", "broken.yaml"); }).find("broken.yaml:"), std::string::npos);
  EXPECT_EQ(error_of([] { Node::from_string("- 1\n- 2\n", "list.yaml"); }),
            "list.yaml: the document must be a mapping of keys to values (got a list)");
}

// yaml-cpp keeps both entries of a repeated key and node[key] takes the first: the second value
// (or a second robots: block) would be silently ignored. Every mapping is checked at load.
TEST(Config, DuplicateKeysAreRefusedNamingBothLines) {
  EXPECT_EQ(error_of([] { Node::from_string("rate_hz: 1\nname: x\nrate_hz: 2\n", "d.yaml"); }),
            "d.yaml:3: rate_hz: duplicate key (first at line 1)");
  EXPECT_EQ(error_of([] {
              Node::from_string("robots:\n  - id: r1\nlaunch: {}\nrobots:\n  - id: r2\n", "two_blocks.yaml");
            }),
            "two_blocks.yaml:4: robots: duplicate key (first at line 1)");
  EXPECT_EQ(error_of([] {
              Node::from_string("robots:\n  - id: r1\n    components:\n      - type: player\n"
                                "        params: {rate_hz: 5, rate_hz: 6}\n",
                                "nested.yaml");
            }),
            "nested.yaml:5: robots[0].components[0].params.rate_hz: duplicate key (first at line 5)");
  EXPECT_NO_THROW(Node::from_string("a: {x: 1}\nb: {x: 1}\n", "same_key_other_maps.yaml"));
}

TEST(Config, AliasesExpandingWithoutEndAreRefused) {
  // Each level doubles the values a walk visits: 2^30 of them from a few hundred bytes.
  std::string text = "a0: [x, x]\n";
  for (int i = 1; i <= 30; ++i) {
    text += "a" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    const std::string prev = i == 1 ? "[x, x]" : "*l" + std::to_string(i - 1);
    text += prev + ", " + prev + "]\n";
  }
  EXPECT_NE(error_of([&] { Node::from_string(text, "laughs.yaml"); }).find("aliases expanding without end"),
            std::string::npos);
}

TEST(Config, NonRegularAndOversizedFilesAreRefusedNamingTheFile) {
  EXPECT_EQ(error_of([] { Node::load_file("/dev/zero"); }),
            "/dev/zero: cannot read the config file: not a regular file (a fifo, device or folder is refused)");
  const std::string dir = ::testing::TempDir() + "/config_test_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { Node::load_file(fifo); }),
            fifo + ": cannot read the config file: not a regular file (a fifo, device or folder is refused)");
  const std::string big = dir + "/big.yaml";
  { std::ofstream(big) << "a: 1\n"; }
  std::filesystem::resize_file(big, kMaxConfigBytes + 1);  // sparse: no real disk used
  EXPECT_NE(error_of([&] { Node::load_file(big); }).find(big + ": cannot read the config file: the file has"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Config, SkippedSubtreesAreNotChecked) {
  Node root = Node::from_string("a: 1\nother:\n  anything: 2\n", "s.yaml");
  root.required<int>("a");
  root.skip("other");
  EXPECT_NO_THROW(root.check_all_keys_used());
}

TEST(Config, ResolvesPathsRelativeToTheFile) {
  Node root = Node::from_string("p: x\n", "inline");
  EXPECT_EQ(root.resolve_path("data/scans"), "data/scans");
  EXPECT_EQ(root.resolve_path("/abs"), "/abs");
}

}  // namespace
}  // namespace semmap::config
