#pragma once
// A typed DDS reader that calls back with every valid sample, optionally only those of one robot.
// Callbacks run on a Fast DDS thread, one at a time per reader: keep them short, hand heavy work
// to the component's own thread.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "semmap/runtime/logger.hpp"
#include "semmap/runtime/participant.hpp"
#include "semmap/runtime/topics.hpp"

namespace semmap::runtime {

template <class PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(const Message&)>;
  // Called with the message of an exception the callback threw (it must not escape into Fast DDS).
  using ErrorCallback = std::function<void(const std::string&)>;

  // robot_filter: when set, samples of other robots are dropped before the callback.
  Reader(std::shared_ptr<Participant> participant, const TopicSpec& spec, Callback callback,
         std::optional<std::string> robot_filter = std::nullopt, ErrorCallback on_error = nullptr)
      : participant_(std::move(participant)),
        listener_(spec.name, std::move(callback), std::move(robot_filter), std::move(on_error)) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    eprosima::fastdds::dds::Topic& topic = participant_->topic(spec.name, type);
    reader_ = participant_->subscriber().create_datareader_with_profile(&topic, spec.qos_profile, &listener_);
    if (reader_ == nullptr) {
      throw DdsError("cannot create a reader on " + spec.name + " with QoS profile '" + spec.qos_profile + "'");
    }
  }
  ~Reader() {
    if (reader_ == nullptr) return;
    reader_->set_listener(nullptr);
    participant_->subscriber().delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    Listener(std::string topic, Callback callback, std::optional<std::string> robot_filter, ErrorCallback on_error)
        : topic_(std::move(topic)),
          callback_(std::move(callback)),
          robot_filter_(std::move(robot_filter)),
          on_error_(std::move(on_error)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&message_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (robot_filter_ && message_.robot_id() != *robot_filter_) continue;
        try {
          callback_(message_);
        } catch (const std::exception& e) {
          const std::string why = "while handling a sample of " + topic_ + ": " + e.what();
          if (on_error_) {
            on_error_(why);
          } else {
            Logger("", "dds").error(why);
          }
        }
      }
    }

   private:
    std::string topic_;
    Callback callback_;
    std::optional<std::string> robot_filter_;
    ErrorCallback on_error_;
    Message message_;  // reused: large sequences keep their capacity between samples
  };

  std::shared_ptr<Participant> participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace semmap::runtime
