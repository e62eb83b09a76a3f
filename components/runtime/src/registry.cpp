#include "semmap/runtime/registry.hpp"

#include <stdexcept>

namespace semmap::runtime {

void ComponentRegistry::add(const std::string& type, const std::string& description, Factory factory) {
  if (!entries_.emplace(type, Entry{description, std::move(factory)}).second) {
    throw std::logic_error("component type '" + type + "' registered twice");
  }
}

std::unique_ptr<Component> ComponentRegistry::create(const std::string& type) const {
  auto it = entries_.find(type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [name, entry] : entries_) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument("unknown component type '" + type + "' (known types: " + known + ")");
  }
  return it->second.factory();
}

std::vector<std::string> ComponentRegistry::types() const {
  std::vector<std::string> result;
  for (const auto& [name, entry] : entries_) result.push_back(name);
  return result;
}

const std::string& ComponentRegistry::description(const std::string& type) const {
  return entries_.at(type).description;
}

}  // namespace semmap::runtime
