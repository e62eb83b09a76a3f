#pragma once
// The DDS type support every semmap reader and writer registers: fastddsgen's, except that a
// payload it cannot deserialize is refused (false: Fast DDS drops the sample) instead of throwing.
// The generated code catches only Fast CDR's NotEnoughMemoryException; a foreign writer's payload
// with a bad encapsulation makes it throw BadParamException (found by fuzzing:
// tests/fuzz/corpus/dds_trajectory), which nothing on a reader's path caught.

#include <exception>
#include <string>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "semmap/runtime/logger.hpp"

namespace semmap::runtime {

// Logged once per process and type: a flood of bad payloads must not flood the log.
void note_undeserializable(const std::string& type_name, const std::string& why);

template <class PubSubType>
class CheckedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception& e) {
      note_undeserializable(this->getName(), e.what());
    } catch (const std::exception& e) {
      note_undeserializable(this->getName(), e.what());
    }
    return false;
  }
};

}  // namespace semmap::runtime
