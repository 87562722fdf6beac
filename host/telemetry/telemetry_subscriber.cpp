#include "host/telemetry/telemetry_subscriber.h"

#include <condition_variable>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <string>

#include "FirmwareInfoPubSubTypes.h"
#include "JointStatePubSubTypes.h"
#include "TelemetryPubSubTypes.h"
#include "host/common/input_error.h"
#include "shared/telemetry/telemetry_qos.h"
#include "shared/telemetry/telemetry_topics.h"

namespace ep::telemetry {

namespace dds = eprosima::fastdds::dds;

namespace {

TelemetryRecord record_of(const ep_msgs::msg::Telemetry& message) {
  TelemetryRecord record;
  record.stamp_ns = telemetry::ns_from_stamp(message.stamp());
  record.tick = message.tick();
  record.state = message.state();
  record.state_name = message.state_name();
  record.safe_cause = message.safe_cause();
  record.safe_cause_name = message.safe_cause_name();
  record.mode_name = message.mode_name();
  record.overruns = message.overruns();
  record.jitter_ns = message.jitter_ns();
  record.neuron_activation = message.neuron_activation();
  record.saturated_joints = message.saturated_joints();
  record.telemetry_dropped = message.telemetry_dropped();
  record.not_believed = {message.ignored_frames(),  message.implausible_replies(),
                         message.duplicate_replies(), message.bad_sync_frames(),
                         message.early_syncs(),     message.foreign_commands()};
  record.angle_rad = message.angle_rad();
  record.velocity_rad_s = message.velocity_rad_s();
  record.measured_torque_nm = message.measured_torque_nm();
  record.commanded_torque_nm = message.commanded_torque_nm();
  return record;
}

FirmwareInfoRecord info_record_of(const ep_msgs::msg::FirmwareInfo& message) {
  FirmwareInfoRecord record;
  record.stamp_ns = telemetry::ns_from_stamp(message.stamp());
  record.package_version = message.package_version();
  record.source_revision = message.source_revision();
  record.weights_format_versions = message.weights_format_versions();
  record.actuators_format_version = message.actuators_format_version();
  return record;
}

// The firmware's writers' policy (shared/telemetry/telemetry_qos.h): the samples written before
// this reader was discovered still arrive.
dds::DataReaderQos reader_qos(const dds::Subscriber& subscriber) {
  dds::DataReaderQos qos = subscriber.get_default_datareader_qos();
  apply_telemetry_qos(qos);
  return qos;
}

}  // namespace

// The listener runs on DDS's own threads; it only moves samples into the queue.
struct TelemetrySubscriber::Participant : dds::DataReaderListener {
  dds::DomainParticipant* participant = nullptr;
  dds::DataReader* telemetry_reader = nullptr;
  dds::DataReader* joint_reader = nullptr;
  dds::DataReader* info_reader = nullptr;
  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::deque<TelemetryRecord> queue;
  std::uint64_t joint_states = 0;
  std::vector<std::string> last_joint_names;
  std::optional<FirmwareInfoRecord> firmware_info;

  ~Participant() override {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    if (reader->get_topicdescription()->get_name() == kTelemetryTopic) {
      ep_msgs::msg::Telemetry message;
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        TelemetryRecord record = record_of(message);
        {
          const std::lock_guard lock(mutex);
          queue.push_back(std::move(record));
        }
        arrived.notify_one();
      }
    } else if (reader->get_topicdescription()->get_name() == kFirmwareInfoTopic) {
      ep_msgs::msg::FirmwareInfo message;
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        FirmwareInfoRecord record = info_record_of(message);
        const std::lock_guard lock(mutex);
        firmware_info = std::move(record);
      }
    } else {
      sensor_msgs::msg::JointState message;
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const std::lock_guard lock(mutex);
        ++joint_states;
        last_joint_names = message.name();
      }
    }
  }
};

TelemetrySubscriber::TelemetrySubscriber(const SubscriberOptions& options)
    : participant_(new Participant) {
  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos participant_qos = factory->get_default_participant_qos();
  if (options.profile_path) {
    if (factory->load_XML_profiles_file(*options.profile_path) != ReturnCode_t::RETCODE_OK) {
      throw InputError(*options.profile_path +
                       ": Fast DDS could not load it as an XML profiles file");
    }
    if (factory->get_participant_qos_from_profile(options.profile_name, participant_qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw InputError(*options.profile_path + ": no participant profile named \"" +
                       options.profile_name + "\"");
    }
  }
  participant_qos.name("ep-telemetry");
  participant_->participant = factory->create_participant(options.domain, participant_qos);
  if (participant_->participant == nullptr) {
    throw InputError("DDS refused the participant on domain " + std::to_string(options.domain) +
                     (options.profile_path
                          ? " with the profile " + *options.profile_path + " (check its security files)"
                          : std::string()));
  }
  dds::DomainParticipant& participant = *participant_->participant;
  dds::TypeSupport joint_type(new sensor_msgs::msg::JointStatePubSubType());
  dds::TypeSupport telemetry_type(new ep_msgs::msg::TelemetryPubSubType());
  dds::TypeSupport info_type(new ep_msgs::msg::FirmwareInfoPubSubType());
  joint_type.register_type(&participant);
  telemetry_type.register_type(&participant);
  info_type.register_type(&participant);
  dds::Topic* joint_topic = participant.create_topic(kJointStatesTopic, joint_type.get_type_name(),
                                                     dds::TOPIC_QOS_DEFAULT);
  dds::Topic* telemetry_topic = participant.create_topic(
      kTelemetryTopic, telemetry_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  dds::Topic* info_topic = participant.create_topic(kFirmwareInfoTopic, info_type.get_type_name(),
                                                    dds::TOPIC_QOS_DEFAULT);
  dds::Subscriber* subscriber = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (joint_topic == nullptr || telemetry_topic == nullptr || info_topic == nullptr ||
      subscriber == nullptr) {
    throw InputError("DDS refused the telemetry topics (check the permissions file)");
  }
  const dds::DataReaderQos qos = reader_qos(*subscriber);
  participant_->telemetry_reader =
      subscriber->create_datareader(telemetry_topic, qos, participant_.get());
  participant_->joint_reader = subscriber->create_datareader(joint_topic, qos, participant_.get());
  dds::DataReaderQos info_qos = qos;
  info_qos.history().depth = 1;
  participant_->info_reader =
      subscriber->create_datareader(info_topic, info_qos, participant_.get());
  if (participant_->telemetry_reader == nullptr || participant_->joint_reader == nullptr ||
      participant_->info_reader == nullptr) {
    throw InputError("DDS refused the telemetry readers (check the permissions file)");
  }
}

TelemetrySubscriber::~TelemetrySubscriber() = default;

std::optional<TelemetryRecord> TelemetrySubscriber::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(participant_->mutex);
  if (!participant_->arrived.wait_for(lock, timeout, [&] { return !participant_->queue.empty(); })) {
    return std::nullopt;
  }
  TelemetryRecord record = std::move(participant_->queue.front());
  participant_->queue.pop_front();
  return record;
}

std::vector<std::string> TelemetrySubscriber::last_joint_state_names() const {
  const std::lock_guard lock(participant_->mutex);
  return participant_->last_joint_names;
}

std::uint64_t TelemetrySubscriber::joint_states_received() const {
  const std::lock_guard lock(participant_->mutex);
  return participant_->joint_states;
}

std::optional<FirmwareInfoRecord> TelemetrySubscriber::firmware_info() const {
  const std::lock_guard lock(participant_->mutex);
  return participant_->firmware_info;
}

int TelemetrySubscriber::matched_writers() const {
  dds::SubscriptionMatchedStatus status;
  participant_->telemetry_reader->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace ep::telemetry
