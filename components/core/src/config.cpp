#include "semmap/core/config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <type_traits>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap::config {

struct Node::Document {
  std::string source;                                  // file name, or a stand-in for a string
  bool from_file = false;
  std::set<std::string> used;                          // key paths that were read
  std::set<std::string> skipped;                       // key paths whose subtree is not checked
  std::map<std::string, std::set<std::string>> asked;  // parent path -> keys a reader asked for
};

namespace {

// ":12" for a mark on line 12 ("" without a mark). Built by appending: GCC 12 warns falsely
// (-Wrestrict) on `":" + std::to_string(...)`.
std::string line_suffix(const YAML::Mark& mark) {
  std::string suffix;
  if (mark.is_null()) return suffix;
  suffix += ':';
  suffix += std::to_string(mark.line + 1);
  return suffix;
}

std::string join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

template <class T>
constexpr const char* expected_name() {
  if constexpr (std::is_same_v<T, bool>) {
    return "true or false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "a string";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "a number";
  } else if constexpr (std::is_unsigned_v<T>) {
    return "a non-negative integer";
  } else {
    return "an integer";
  }
}

// Every mapping of the document, once at load: a key given twice is an error naming both lines
// (yaml-cpp keeps both entries, and `node[key]` would silently take the first). The walk is
// bounded, so a document of aliases that expands exponentially cannot hang it.
void check_duplicate_keys(const YAML::Node& yaml, const std::string& path, const std::string& source,
                          std::size_t& budget, std::size_t depth = 0) {
  // An alias inside its own anchor (`a: &a [*a]`) makes yaml-cpp build a cycle: without a depth
  // bound the walk overflowed the stack (found by fuzzing: tests/fuzz/corpus/config_yaml).
  if (depth > kMaxConfigDepth) {
    throw ConfigError(source + line_suffix(yaml.Mark()) + ": " + (path.empty() ? "(top level)" : path) +
                      ": nested deeper than " + std::to_string(kMaxConfigDepth) +
                      " levels (an alias inside its own anchor?)");
  }
  if (budget == 0) {
    throw ConfigError(source + line_suffix(yaml.Mark()) + ": " + (path.empty() ? "(top level)" : path) +
                      ": the document has more than " + std::to_string(kMaxConfigNodes) +
                      " values (aliases expanding without end?)");
  }
  --budget;
  if (yaml.IsMap()) {
    std::map<std::string, YAML::Mark> first;
    for (const auto& entry : yaml) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : YAML::Dump(entry.first);
      const auto [it, inserted] = first.emplace(key, entry.first.Mark());
      if (!inserted) {
        std::string message = source + line_suffix(entry.first.Mark()) + ": " + join(path, key) + ": duplicate key";
        if (!it->second.is_null()) message += " (first at line " + std::to_string(it->second.line + 1) + ")";
        throw ConfigError(message);
      }
      check_duplicate_keys(entry.second, join(path, key), source, budget, depth + 1);
    }
  } else if (yaml.IsSequence()) {
    for (std::size_t i = 0; i < yaml.size(); ++i) {
      check_duplicate_keys(yaml[i], path + "[" + std::to_string(i) + "]", source, budget, depth + 1);
    }
  }
}

}  // namespace

Node::Node(std::shared_ptr<Document> document, YAML::Node yaml, std::string path)
    : document_(std::move(document)), yaml_(std::move(yaml)), path_(std::move(path)) {}

Node Node::load_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path + ": cannot read the config file");
  ResourceLimits limits;
  limits.max_file_bytes = kMaxConfigBytes;
  std::string text;
  try {
    text = read_bounded_file(path, limits);  // a fifo, a device or a huge file is refused, naming it
  } catch (const ParseError& e) {
    throw ConfigError(path + ": cannot read the config file: " + e.reason());
  }
  Node node = from_string(text, path);
  node.document_->from_file = true;
  return node;
}

Node Node::from_string(const std::string& text, const std::string& source_name) {
  auto document = std::make_shared<Document>();
  document->source = source_name;
  YAML::Node yaml;
  try {
    yaml = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + line_suffix(e.mark) + ": not valid YAML: " + e.msg);
  }
  if (!yaml.IsMap()) {
    throw ConfigError(source_name + ": the document must be a mapping of keys to values (got " +
                      describe(yaml) + ")");
  }
  std::size_t budget = kMaxConfigNodes;
  check_duplicate_keys(yaml, "", source_name, budget);
  return Node(document, yaml, "");
}

const std::string& Node::source() const { return document_->source; }

std::string Node::where() const {
  return document_->source + line_suffix(yaml_.Mark()) + ": " + (path_.empty() ? "(top level)" : path_);
}

std::string Node::where(const std::string& key) const {
  const YAML::Node& self = yaml_;
  YAML::Node value = self[key];
  const YAML::Mark mark = value.IsDefined() && !value.Mark().is_null() ? value.Mark() : self.Mark();
  return document_->source + line_suffix(mark) + ": " + key_path(key);
}

std::string Node::key_path(const std::string& key) const { return join(path_, key); }

std::string Node::source_dir() const {
  if (!document_->from_file) return "";
  return std::filesystem::path(document_->source).parent_path().string();
}

std::string Node::resolve_path(const std::string& value) const {
  std::filesystem::path p(value);
  if (p.is_absolute() || source_dir().empty()) return value;
  return (std::filesystem::path(source_dir()) / p).lexically_normal().string();
}

std::string Node::dump() const { return YAML::Dump(yaml_); }

bool Node::has(const std::string& key) const {
  document_->asked[path_].insert(key);
  const YAML::Node& self = yaml_;
  return self[key].IsDefined();
}

YAML::Node Node::lookup(const std::string& key) const {
  document_->asked[path_].insert(key);
  const YAML::Node& self = yaml_;
  YAML::Node value = self[key];
  if (value.IsDefined()) document_->used.insert(key_path(key));
  return value;
}

void Node::skip(const std::string& key) const {
  lookup(key);
  document_->skipped.insert(key_path(key));
}

void Node::fail(const std::string& key, const std::string& rule) const {
  throw ConfigError(where(key) + ": " + rule);
}

void Node::check(const std::optional<OptionError>& error) const {
  if (error) fail(error->field, error->rule);
}

template <class T>
T Node::convert(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar()) fail(key, std::string("expected ") + expected_name<T>() + ", got " + describe(value));
  const std::string& text = value.Scalar();
  if constexpr (std::is_same_v<T, std::string>) {
    return text;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (text == "true") return true;
    if (text == "false") return false;
    fail(key, std::string("expected true or false, got ") + describe(value));
  } else if constexpr (std::is_arithmetic_v<T>) {
    T result{};
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (!text.empty() && *begin == '+') ++begin;
    auto [ptr, ec] = std::from_chars(begin, end, result);
    if (ec == std::errc::result_out_of_range) {
      fail(key, std::string("value out of range for ") + expected_name<T>() + ", got " + describe(value));
    }
    if (ec != std::errc() || ptr != end || begin == end) {
      fail(key, std::string("expected ") + expected_name<T>() + ", got " + describe(value));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(result)) fail(key, "expected a finite number, got " + describe(value));
    }
    return result;
  }
}

template <class T>
T Node::required(const std::string& key) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) fail(key, std::string("missing required key (") + expected_name<T>() + ")");
  return convert<T>(value, key);
}

template <class T>
T Node::optional(const std::string& key, const T& default_value) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) return default_value;
  return convert<T>(value, key);
}

template <class T>
std::vector<T> Node::required_list(const std::string& key) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) fail(key, std::string("missing required key (a list of ") + expected_name<T>() + ")");
  return optional_list<T>(key, {});
}

template <class T>
std::vector<T> Node::optional_list(const std::string& key, const std::vector<T>& default_value) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) return default_value;
  if (!value.IsSequence()) fail(key, std::string("expected a list of ") + expected_name<T>() + ", got " + describe(value));
  std::vector<T> result;
  for (std::size_t i = 0; i < value.size(); ++i) {
    result.push_back(convert<T>(value[i], key + "[" + std::to_string(i) + "]"));
  }
  return result;
}

Node Node::required_child(const std::string& key) const {
  std::optional<Node> child = optional_child(key);
  if (!child) fail(key, "missing required section (a mapping)");
  return *child;
}

std::optional<Node> Node::optional_child(const std::string& key) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) return std::nullopt;
  if (!value.IsMap()) fail(key, "expected a mapping, got " + describe(value));
  return Node(document_, value, key_path(key));
}

std::vector<Node> Node::required_children(const std::string& key) const {
  const YAML::Node& self = yaml_;
  if (!self[key].IsDefined()) {
    lookup(key);
    fail(key, "missing required key (a list of mappings)");
  }
  return optional_children(key);
}

std::vector<Node> Node::optional_children(const std::string& key) const {
  YAML::Node value = lookup(key);
  if (!value.IsDefined()) return {};
  if (!value.IsSequence()) fail(key, "expected a list of mappings, got " + describe(value));
  std::vector<Node> result;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) fail(item, "expected a mapping, got " + describe(value[i]));
    document_->used.insert(key_path(item));
    result.push_back(Node(document_, value[i], key_path(item)));
  }
  return result;
}

void Node::check_all_keys_used() const { check_unused(yaml_, path_); }

void Node::check_unused(const YAML::Node& yaml, const std::string& path) const {
  if (document_->skipped.count(path)) return;
  if (yaml.IsMap()) {
    for (const auto& entry : yaml) {
      const std::string key = entry.first.Scalar();
      const std::string child = join(path, key);
      if (!document_->used.count(child)) {
        std::string message = document_->source + line_suffix(entry.first.Mark()) + ": " + child + ": unknown key";
        const auto asked = document_->asked.find(path);
        if (asked != document_->asked.end() && !asked->second.empty()) {
          message += " (expected one of:";
          for (const auto& known : asked->second) message += " " + known;
          message += ")";
        }
        throw ConfigError(message);
      }
      check_unused(entry.second, child);
    }
  } else if (yaml.IsSequence()) {
    for (std::size_t i = 0; i < yaml.size(); ++i) {
      check_unused(yaml[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

void read_resource_limits(const Node& node, ResourceLimits& limits) {
  limits.max_file_bytes = node.optional("max_file_bytes", limits.max_file_bytes);
  limits.max_decompressed_bytes = node.optional("max_decompressed_bytes", limits.max_decompressed_bytes);
  limits.max_grid_cells = node.optional("max_grid_cells", limits.max_grid_cells);
  limits.max_cloud_points = node.optional("max_cloud_points", limits.max_cloud_points);
  limits.max_elements = node.optional("max_elements", limits.max_elements);
  node.check(limits.Validate());
  node.check_all_keys_used();
}

#define SEMMAP_CONFIG_INSTANTIATE(T)                                                        \
  template T Node::required<T>(const std::string&) const;                                  \
  template T Node::optional<T>(const std::string&, const T&) const;                        \
  template std::vector<T> Node::required_list<T>(const std::string&) const;                \
  template std::vector<T> Node::optional_list<T>(const std::string&, const std::vector<T>&) \
      const;

SEMMAP_CONFIG_INSTANTIATE(bool)
SEMMAP_CONFIG_INSTANTIATE(int)
SEMMAP_CONFIG_INSTANTIATE(std::int64_t)
SEMMAP_CONFIG_INSTANTIATE(std::uint32_t)
SEMMAP_CONFIG_INSTANTIATE(std::uint64_t)
SEMMAP_CONFIG_INSTANTIATE(double)
SEMMAP_CONFIG_INSTANTIATE(std::string)
#undef SEMMAP_CONFIG_INSTANTIATE

}  // namespace semmap::config
