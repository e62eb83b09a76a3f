#pragma once
// RAII ownership of a Fast DDS DomainParticipant with one publisher, one subscriber and its topics.
// Profiles are loaded (once per process) before any QoS is read.

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "semmap/runtime/dds_settings.hpp"

namespace semmap::runtime {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads semmap's profiles (the embedded default, or settings.profiles_file) into the Fast DDS
// factory. Idempotent; throws DdsError when a second, different file is requested or a file fails.
void load_profiles(const DdsSettings& settings);

class Participant {
 public:
  Participant(const DdsSettings& settings, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& native() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher();
  eprosima::fastdds::dds::Subscriber& subscriber();
  // The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic& topic(const std::string& name, const eprosima::fastdds::dds::TypeSupport& type);
  int domain_id() const { return domain_id_; }

 private:
  std::mutex mutex_;
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace semmap::runtime
