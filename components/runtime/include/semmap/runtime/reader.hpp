#pragma once
// A typed DDS reader that calls back with every valid sample, optionally only those of one robot.
// Every sample is checked first (sample_checks.hpp): one that fails is dropped, counted and logged
// once per cause, and never reaches the callback. Callbacks run on a Fast DDS thread, one at a
// time per reader: keep them short, hand heavy work to the component's own thread.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "semmap/core/robot_id.hpp"
#include "semmap/runtime/checked_type.hpp"
#include "semmap/runtime/component.hpp"
#include "semmap/runtime/logger.hpp"
#include "semmap/runtime/participant.hpp"
#include "semmap/runtime/sample_checks.hpp"
#include "semmap/runtime/sample_drops.hpp"
#include "semmap/runtime/topics.hpp"

namespace semmap::runtime {

template <class PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(const Message&)>;
  // Called with the message of an exception the callback threw (it must not escape into Fast DDS).
  using ErrorCallback = std::function<void(const std::string&)>;

  // robot_filter: when set, samples of other robots are dropped before the callback. Refused
  // samples are counted in the component's drops and checked against its limits.
  Reader(ComponentContext& context, const TopicSpec& spec, Callback callback,
         std::optional<std::string> robot_filter = std::nullopt, ErrorCallback on_error = nullptr)
      : Reader(context.participant, spec, std::move(callback), std::move(robot_filter), std::move(on_error),
               context.limits, context.drops ? context.drops : std::make_shared<SampleDrops>(context.logger)) {}

  // Without a component (tools and tests): default limits, drops logged as "dds".
  Reader(std::shared_ptr<Participant> participant, const TopicSpec& spec, Callback callback,
         std::optional<std::string> robot_filter = std::nullopt, ErrorCallback on_error = nullptr,
         const ResourceLimits& limits = default_resource_limits(), std::shared_ptr<SampleDrops> drops = nullptr)
      : participant_(std::move(participant)),
        drops_(drops ? std::move(drops) : std::make_shared<SampleDrops>(Logger("", "dds"))),
        listener_(spec.name, std::move(callback), std::move(robot_filter), std::move(on_error), limits, drops_.get()) {
    eprosima::fastdds::dds::TypeSupport type(new CheckedType<PubSubType>());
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
    Listener(std::string topic, Callback callback, std::optional<std::string> robot_filter, ErrorCallback on_error,
             const ResourceLimits& limits, SampleDrops* drops)
        : topic_(std::move(topic)),
          callback_(std::move(callback)),
          robot_filter_(std::move(robot_filter)),
          on_error_(std::move(on_error)),
          limits_(limits),
          drops_(drops) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&message_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (robot_filter_ && message_.robot_id() != *robot_filter_) continue;
        if (const SampleCheck defect = check_sample(message_, limits_)) {
          drops_->record(topic_, defect->cause, "from '" + printable(message_.robot_id(), 40) + "': " + defect->text());
          continue;
        }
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
    ResourceLimits limits_;
    SampleDrops* drops_;  // owned by the Reader, which outlives the listener's use
    Message message_;  // reused: large sequences keep their capacity between samples
  };

  std::shared_ptr<Participant> participant_;
  std::shared_ptr<SampleDrops> drops_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace semmap::runtime
