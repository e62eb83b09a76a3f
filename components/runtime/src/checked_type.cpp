#include "semmap/runtime/checked_type.hpp"

#include <mutex>
#include <set>

namespace semmap::runtime {

void note_undeserializable(const std::string& type_name, const std::string& why) {
  static std::mutex mutex;
  static std::set<std::string> noted;
  std::lock_guard<std::mutex> lock(mutex);
  if (!noted.insert(type_name).second) return;
  Logger("", "dds").warn("dropped a sample of type " + type_name + " that cannot be deserialized (" + why +
                         "); further ones of this type are dropped without a line");
}

}  // namespace semmap::runtime
