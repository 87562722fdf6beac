#include "firmware/linux/dds_telemetry.h"

#include <ctime>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "FirmwareInfoPubSubTypes.h"
#include "JointStatePubSubTypes.h"
#include "TelemetryPubSubTypes.h"
#include "firmware/linux/firmware_error.h"
#include "firmware/linux/firmware_version.h"
#include "shared/robot/robot_layout.h"
#include "shared/telemetry/telemetry_qos.h"
#include "shared/telemetry/telemetry_topics.h"

namespace ep::firmware {

namespace dds = eprosima::fastdds::dds;

struct DdsTelemetry::Participant {
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Topic* joint_topic = nullptr;
  dds::Topic* telemetry_topic = nullptr;
  dds::Topic* info_topic = nullptr;
  dds::DataWriter* joint_writer = nullptr;
  dds::DataWriter* telemetry_writer = nullptr;
  dds::DataWriter* info_writer = nullptr;
  sensor_msgs::msg::JointState joint_state;
  ep_msgs::msg::Telemetry telemetry;

  ~Participant() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

namespace {

builtin_interfaces::msg::Time stamp_of(std::int64_t wall_time_ns) {
  return telemetry::stamp_from_ns<builtin_interfaces::msg::Time>(wall_time_ns);
}

dds::DataWriterQos writer_qos(const dds::Publisher& publisher, std::int32_t depth) {
  dds::DataWriterQos qos = publisher.get_default_datawriter_qos();
  telemetry::apply_telemetry_qos(qos, depth);
  return qos;
}

ep_msgs::msg::FirmwareInfo info_message(const FirmwareVersion& version) {
  timespec wall{};
  clock_gettime(CLOCK_REALTIME, &wall);
  ep_msgs::msg::FirmwareInfo info;
  info.stamp(stamp_of(std::int64_t(wall.tv_sec) * 1000000000 + wall.tv_nsec));
  info.package_version(version.package_version);
  info.source_revision(version.source_revision);
  info.weights_format_versions().assign(version.weights_format_versions.begin(),
                                        version.weights_format_versions.end());
  info.actuators_format_version(version.actuators_format_version);
  return info;
}

// The measured joints of `sample` into `joint_state`; false when there are none.
bool fill_joint_state(const TelemetrySample& sample, const builtin_interfaces::msg::Time& stamp,
                      sensor_msgs::msg::JointState& joint_state) {
  // Only measured joints: ROS 2's JointState may name any subset of a robot's joints, and a
  // joint that is absent is "not known" to every consumer, where a 0 would read as 0 rad.
  if (sample.measured_joints == 0) return false;
  joint_state.header().stamp(stamp);
  joint_state.name().clear();
  joint_state.position().clear();
  joint_state.velocity().clear();
  joint_state.effort().clear();
  for (std::size_t joint = 0; joint < std::size_t(kJointCount); ++joint) {
    if ((sample.measured_joints & (1u << joint)) == 0) continue;
    joint_state.name().emplace_back(robot::kActuatedJointNames[joint]);
    joint_state.position().push_back(double(sample.angle_rad[joint]));
    joint_state.velocity().push_back(double(sample.velocity_rad_s[joint]));
    joint_state.effort().push_back(double(sample.measured_torque_nm[joint]));
  }
  return true;
}

}  // namespace

DdsTelemetry::DdsTelemetry(const DdsOptions& options) : participant_(new Participant) {
  dds::DomainParticipantFactory* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos participant_qos = factory->get_default_participant_qos();
  if (options.profile_path) {
    if (factory->load_XML_profiles_file(*options.profile_path) != ReturnCode_t::RETCODE_OK) {
      throw FirmwareError("--dds-profile " + *options.profile_path +
                          ": Fast DDS could not load it as an XML profiles file");
    }
    if (factory->get_participant_qos_from_profile("ep_firmware", participant_qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw FirmwareError("--dds-profile " + *options.profile_path +
                          ": no participant profile named \"ep_firmware\"");
    }
  }
  participant_qos.name("ep-firmware");
  participant_->participant = factory->create_participant(options.domain, participant_qos);
  if (participant_->participant == nullptr) {
    throw FirmwareError("DDS refused the participant on domain " + std::to_string(options.domain) +
                        (options.profile_path ? " with the profile " + *options.profile_path +
                                                    " (check its security files)"
                                              : std::string()));
  }
  dds::DomainParticipant& participant = *participant_->participant;
  dds::TypeSupport joint_type(new sensor_msgs::msg::JointStatePubSubType());
  dds::TypeSupport telemetry_type(new ep_msgs::msg::TelemetryPubSubType());
  dds::TypeSupport info_type(new ep_msgs::msg::FirmwareInfoPubSubType());
  joint_type.register_type(&participant);
  telemetry_type.register_type(&participant);
  info_type.register_type(&participant);
  participant_->joint_topic = participant.create_topic(
      telemetry::kJointStatesTopic, joint_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  participant_->telemetry_topic = participant.create_topic(
      telemetry::kTelemetryTopic, telemetry_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  participant_->info_topic = participant.create_topic(
      telemetry::kFirmwareInfoTopic, info_type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  participant_->publisher = participant.create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (participant_->joint_topic == nullptr || participant_->telemetry_topic == nullptr ||
      participant_->info_topic == nullptr || participant_->publisher == nullptr) {
    throw FirmwareError("DDS refused the telemetry topics (check the permissions file)");
  }
  const dds::DataWriterQos qos = writer_qos(*participant_->publisher, telemetry::kHistoryDepth);
  participant_->joint_writer = participant_->publisher->create_datawriter(participant_->joint_topic, qos);
  participant_->telemetry_writer =
      participant_->publisher->create_datawriter(participant_->telemetry_topic, qos);
  participant_->info_writer = participant_->publisher->create_datawriter(
      participant_->info_topic,
      writer_qos(*participant_->publisher, telemetry::kFirmwareInfoDepth));
  if (participant_->joint_writer == nullptr || participant_->telemetry_writer == nullptr ||
      participant_->info_writer == nullptr) {
    throw FirmwareError("DDS refused the telemetry writers (check the permissions file)");
  }
  ep_msgs::msg::FirmwareInfo info = info_message(firmware_version());
  participant_->info_writer->write(&info);

  // Room for every joint once, so that publishing reuses it (this is not the loop's thread,
  // but there is no reason to allocate per tick).
  sensor_msgs::msg::JointState& joint_state = participant_->joint_state;
  joint_state.name().reserve(kJointCount);
  joint_state.position().reserve(kJointCount);
  joint_state.velocity().reserve(kJointCount);
  joint_state.effort().reserve(kJointCount);
}

DdsTelemetry::~DdsTelemetry() = default;

void DdsTelemetry::publish(const TelemetrySample& sample, std::int64_t wall_time_ns,
                           std::uint64_t dropped) {
  const builtin_interfaces::msg::Time stamp = stamp_of(wall_time_ns);
  ep_msgs::msg::Telemetry& telemetry = participant_->telemetry;
  telemetry.stamp(stamp);
  telemetry.tick(sample.tick);
  telemetry.state(std::uint8_t(sample.state));
  telemetry.state_name(state_name(sample.state));
  telemetry.safe_cause(std::uint8_t(sample.cause));
  telemetry.safe_cause_name(safe_cause_name(sample.cause));
  telemetry.mode(std::uint8_t(sample.mode));
  telemetry.mode_name(mode_name(sample.mode));
  telemetry.overruns(sample.overruns);
  telemetry.jitter_ns(sample.jitter_ns);
  telemetry.neuron_activation(sample.neuron_activation);
  telemetry.saturated_joints(sample.saturated_joints);
  telemetry.telemetry_dropped(dropped);
  telemetry.ignored_frames(sample.bus.ignored_frames);
  telemetry.implausible_replies(sample.bus.implausible_replies);
  telemetry.duplicate_replies(sample.bus.duplicate_replies);
  telemetry.bad_sync_frames(sample.bus.bad_sync_frames);
  telemetry.early_syncs(sample.bus.early_syncs);
  telemetry.foreign_commands(sample.bus.foreign_commands);
  for (std::size_t joint = 0; joint < std::size_t(kJointCount); ++joint) {
    telemetry.angle_rad()[joint] = sample.angle_rad[joint];
    telemetry.velocity_rad_s()[joint] = sample.velocity_rad_s[joint];
    telemetry.measured_torque_nm()[joint] = sample.measured_torque_nm[joint];
    telemetry.commanded_torque_nm()[joint] = sample.commanded_torque_nm[joint];
  }
  if (fill_joint_state(sample, stamp, participant_->joint_state)) {
    participant_->joint_writer->write(&participant_->joint_state);
  }
  participant_->telemetry_writer->write(&telemetry);
}

bool DdsTelemetry::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const eprosima::fastrtps::Duration_t duration(double(timeout.count()) / 1000.0);
  const bool joints = participant_->joint_writer->wait_for_acknowledgments(duration) ==
                      ReturnCode_t::RETCODE_OK;
  return participant_->telemetry_writer->wait_for_acknowledgments(duration) ==
             ReturnCode_t::RETCODE_OK &&
         joints;
}

int DdsTelemetry::matched_readers() const {
  dds::PublicationMatchedStatus status;
  participant_->telemetry_writer->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace ep::firmware
