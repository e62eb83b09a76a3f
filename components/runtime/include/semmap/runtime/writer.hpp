#pragma once
// A typed DDS writer: Writer<semmap::msg::PointCloudPubSubType> writes semmap::msg::PointCloud.

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "semmap/runtime/checked_type.hpp"
#include "semmap/runtime/participant.hpp"
#include "semmap/runtime/topics.hpp"

namespace semmap::runtime {

template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(std::shared_ptr<Participant> participant, const TopicSpec& spec)
      : participant_(std::move(participant)), spec_(spec) {
    eprosima::fastdds::dds::TypeSupport type(new CheckedType<PubSubType>());
    eprosima::fastdds::dds::Topic& topic = participant_->topic(spec.name, type);
    writer_ = participant_->publisher().create_datawriter_with_profile(&topic, spec.qos_profile);
    if (writer_ == nullptr) {
      throw DdsError("cannot create a writer on " + spec.name + " with QoS profile '" + spec.qos_profile + "'");
    }
  }
  ~Writer() {
    if (writer_ != nullptr) participant_->publisher().delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns false when the sample could not be written (with lossless QoS: a reader did not catch
  // up within the profile's max_blocking_time).
  bool write(const Message& message) {
    return writer_->write(const_cast<Message*>(&message));
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // Waits until at least `count` readers are matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_readers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // Waits until every matched reliable reader has acknowledged what was written; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto seconds = std::chrono::duration_cast<std::chrono::duration<double>>(timeout).count();
    eprosima::fastrtps::Duration_t max_wait(seconds);
    return writer_->wait_for_acknowledgments(max_wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  const TopicSpec& spec() const { return spec_; }

 private:
  std::shared_ptr<Participant> participant_;
  TopicSpec spec_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace semmap::runtime
