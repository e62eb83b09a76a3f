#pragma once
// Strict configuration: every key of a YAML document must be read exactly once, with the type and
// range the reader expects. An error names the file, the line and the full key path
// ("config/demo.yaml:12: robots[0].components[1].params.rate_hz: must be > 0 (got -1)").
// Nothing is silently corrected or clamped.

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "semmap/core/options.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap::config {

// The largest config file read (bytes), and the most values one document may hold (aliases
// counted every time they are used).
inline constexpr std::uint64_t kMaxConfigBytes = 16ull << 20;
inline constexpr std::size_t kMaxConfigNodes = 1'000'000;
inline constexpr std::size_t kMaxConfigDepth = 100;  // nesting levels of one config document

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One mapping (or the root) of a configuration document, with its key path.
class Node {
 public:
  // Reads a YAML file. Throws ConfigError naming the file when it is missing, unreadable, not a
  // regular file (a fifo or device), larger than kMaxConfigBytes or not YAML, when its root is not
  // a mapping, or when a mapping anywhere in it has a key twice (naming both lines).
  static Node load_file(const std::string& path);
  // Parses YAML text; source_name stands in for the file name in messages.
  static Node from_string(const std::string& text, const std::string& source_name);

  template <class T>
  T required(const std::string& key) const;
  template <class T>
  T optional(const std::string& key, const T& default_value) const;
  template <class T>
  std::vector<T> required_list(const std::string& key) const;
  template <class T>
  std::vector<T> optional_list(const std::string& key, const std::vector<T>& default_value) const;

  bool has(const std::string& key) const;
  // A nested mapping; required_child fails when the key is absent.
  Node required_child(const std::string& key) const;
  std::optional<Node> optional_child(const std::string& key) const;
  // A sequence of mappings, as nodes "key[0]", "key[1]", ...
  std::vector<Node> required_children(const std::string& key) const;
  std::vector<Node> optional_children(const std::string& key) const;
  // Marks a key read without interpreting it (for keys another stage reads).
  void skip(const std::string& key) const;

  // Throws ConfigError for the field of an options struct when Validate() found a problem.
  void check(const std::optional<OptionError>& error) const;
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const;

  // After every reader has run: fails on the first key that nothing read (a typo, or a key of
  // another component), naming it with its full path.
  void check_all_keys_used() const;

  const std::string& path() const { return path_; }
  const std::string& source() const;
  // "file:line: path" of this node, for messages.
  std::string where() const;
  // "file:line: path.key" of one of its keys (the line of the key when present).
  std::string where(const std::string& key) const;
  // The directory of the source file ("" for a string source), for resolving relative paths.
  std::string source_dir() const;
  // A path from the config, resolved relative to the config file's directory.
  std::string resolve_path(const std::string& value) const;
  // Re-serialises this mapping (for passing a component's params to a child process).
  std::string dump() const;

 private:
  struct Document;
  Node(std::shared_ptr<Document> document, YAML::Node yaml, std::string path);

  YAML::Node lookup(const std::string& key) const;  // marks the key used
  std::string key_path(const std::string& key) const;
  void check_unused(const YAML::Node& yaml, const std::string& path) const;
  template <class T>
  T convert(const YAML::Node& value, const std::string& key) const;

  std::shared_ptr<Document> document_;
  YAML::Node yaml_;
  std::string path_;
};

// Reads a limits: mapping (keys: the ResourceLimits fields, each a positive whole number; absent
// keys keep their value in `limits`), strictly (an unknown key is named), and validates it.
void read_resource_limits(const Node& node, ResourceLimits& limits);

}  // namespace semmap::config
