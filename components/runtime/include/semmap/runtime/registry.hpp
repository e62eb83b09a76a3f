#pragma once
// Creates components by type name, as the launcher's config names them.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "semmap/runtime/component.hpp"

namespace semmap::runtime {

class ComponentRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Component>()>;

  // Throws std::logic_error when the type is already registered.
  void add(const std::string& type, const std::string& description, Factory factory);
  // Throws std::invalid_argument naming the unknown type and listing the known ones.
  std::unique_ptr<Component> create(const std::string& type) const;
  bool contains(const std::string& type) const { return entries_.count(type) > 0; }
  std::vector<std::string> types() const;
  const std::string& description(const std::string& type) const;

 private:
  struct Entry {
    std::string description;
    Factory factory;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace semmap::runtime
