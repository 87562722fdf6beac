// The firmware's DDS telemetry as a reader sees it: every field of a sample arrives unchanged
// (the firmware's publisher against the host's subscriber), and with DDS Security configured by
// firmware/linux/deploy/dds-security/make-test-pki.sh an authenticated monitor receives the
// samples while a participant without credentials receives nothing.
#include "firmware/linux/dds_telemetry.h"

#include <chrono>
#include <cstdint>
#include <random>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/linux/firmware_error.h"
#include "firmware/linux/firmware_version.h"
#include "host/telemetry/telemetry_subscriber.h"
#include "shared/telemetry/telemetry_qos.h"
#include "Time.h"
#include "tests/support/temporary_directory.h"

namespace ep::firmware {
namespace {

using std::chrono::milliseconds;

// A domain per test case and process, so test cases running in parallel do not hear each other.
int test_domain(int offset) { return 100 + (int(getpid()) * 3 + offset) % 120; }

TelemetrySample sample_for_tick(std::uint64_t tick) {
  TelemetrySample sample;
  sample.tick = tick;
  sample.state = State::safe;
  sample.cause = SafeCause::joint_out_of_range;
  sample.overruns = 7;
  sample.jitter_ns = -1234;
  sample.neuron_activation = -0.625f;
  sample.saturated_joints = 0b100001;
  sample.measured_joints = 0b111111;
  for (int joint = 0; joint < kJointCount; ++joint) {
    sample.angle_rad[std::size_t(joint)] = 0.1f * float(joint) - 0.2f;
    sample.velocity_rad_s[std::size_t(joint)] = 1.5f * float(joint);
    sample.measured_torque_nm[std::size_t(joint)] = -0.25f * float(joint);
    sample.commanded_torque_nm[std::size_t(joint)] = 0.75f * float(joint) - 2.0f;
  }
  return sample;
}

// Publishes a sample every 10 ms until `reader` has one (or `window` passed); returns it.
std::optional<telemetry::TelemetryRecord> publish_until_received(
    DdsTelemetry& publisher, telemetry::TelemetrySubscriber& reader, milliseconds window) {
  const auto give_up = std::chrono::steady_clock::now() + window;
  std::uint64_t tick = 1;
  while (std::chrono::steady_clock::now() < give_up) {
    publisher.publish(sample_for_tick(tick), 1700000000123456789LL + std::int64_t(tick), 3);
    ++tick;
    if (auto record = reader.next(milliseconds(10))) return record;
  }
  return std::nullopt;
}

// Publishes `sample` every 10 ms until `reader` has a JointState (or `window` passed).
void publish_until_joint_state(DdsTelemetry& publisher, telemetry::TelemetrySubscriber& reader,
                               const TelemetrySample& sample, milliseconds window) {
  const auto give_up = std::chrono::steady_clock::now() + window;
  while (reader.joint_states_received() == 0 && std::chrono::steady_clock::now() < give_up) {
    publisher.publish(sample, 0, 0);
    reader.next(milliseconds(10));
  }
}

TEST(TelemetryStamp, WallTimesRoundTripThroughTheRos2StampExactly) {
  std::mt19937_64 random(1222);
  // Up to 2^31 s: the stamp's seconds are an int32 (year 2038).
  std::uniform_int_distribution<std::int64_t> draw(0, (std::int64_t(1) << 31) * 1'000'000'000 - 1);
  for (int trial = 0; trial < 5000; ++trial) {
    const std::int64_t wall_time_ns = draw(random);
    const auto stamp = telemetry::stamp_from_ns<builtin_interfaces::msg::Time>(wall_time_ns);
    EXPECT_LT(stamp.nanosec(), 1'000'000'000u);
    EXPECT_EQ(telemetry::ns_from_stamp(stamp), wall_time_ns);
  }
}

TEST(DdsTelemetry, EveryFieldOfASampleArrivesUnchanged) {
  const int domain = test_domain(0);
  DdsTelemetry publisher(DdsOptions{domain, std::nullopt});
  telemetry::SubscriberOptions options;
  options.domain = domain;
  telemetry::TelemetrySubscriber reader(options);
  const std::optional<telemetry::TelemetryRecord> record =
      publish_until_received(publisher, reader, milliseconds(10000));
  ASSERT_TRUE(record.has_value()) << "no sample within 10 s on domain " << domain;
  const TelemetrySample expected = sample_for_tick(record->tick);
  EXPECT_EQ(record->stamp_ns, 1700000000123456789LL + std::int64_t(record->tick));
  EXPECT_EQ(record->state, std::uint8_t(State::safe));
  EXPECT_EQ(record->state_name, "SAFE");
  EXPECT_EQ(record->safe_cause, std::uint8_t(SafeCause::joint_out_of_range));
  EXPECT_EQ(record->safe_cause_name, safe_cause_name(SafeCause::joint_out_of_range));
  EXPECT_EQ(record->overruns, 7u);
  EXPECT_EQ(record->jitter_ns, -1234);
  EXPECT_EQ(record->neuron_activation, -0.625f);
  EXPECT_EQ(record->saturated_joints, 0b100001);
  EXPECT_EQ(record->telemetry_dropped, 3u);
  for (std::size_t joint = 0; joint < std::size_t(kJointCount); ++joint) {
    EXPECT_EQ(record->angle_rad[joint], expected.angle_rad[joint]);
    EXPECT_EQ(record->velocity_rad_s[joint], expected.velocity_rad_s[joint]);
    EXPECT_EQ(record->measured_torque_nm[joint], expected.measured_torque_nm[joint]);
    EXPECT_EQ(record->commanded_torque_nm[joint], expected.commanded_torque_nm[joint]);
  }
  // The JointState of the same ticks goes out beside it.
  publish_until_joint_state(publisher, reader, sample_for_tick(1), milliseconds(5000));
  EXPECT_GT(reader.joint_states_received(), 0u);
}

TEST(DdsTelemetry, JointStateNamesOnlyTheMeasuredJoints) {
  const int domain = test_domain(2);
  DdsTelemetry publisher(DdsOptions{domain, std::nullopt});
  telemetry::SubscriberOptions options;
  options.domain = domain;
  telemetry::TelemetrySubscriber reader(options);
  // No joint measured: the telemetry goes out, no JointState does.
  TelemetrySample unmeasured = sample_for_tick(1);
  unmeasured.measured_joints = 0;
  const auto give_up = std::chrono::steady_clock::now() + milliseconds(10000);
  std::optional<telemetry::TelemetryRecord> record;
  while (!record && std::chrono::steady_clock::now() < give_up) {
    publisher.publish(unmeasured, 0, 0);
    record = reader.next(milliseconds(10));
  }
  ASSERT_TRUE(record.has_value()) << "no sample within 10 s on domain " << domain;
  EXPECT_EQ(reader.joint_states_received(), 0u);
  // Three joints measured: a JointState of those three, by name.
  TelemetrySample partial = sample_for_tick(2);
  partial.measured_joints = 0b100101;
  publish_until_joint_state(publisher, reader, partial, milliseconds(5000));
  ASSERT_GT(reader.joint_states_received(), 0u);
  EXPECT_EQ(reader.last_joint_state_names(),
            (std::vector<std::string>{"hip_l", "ankle_l", "ankle_r"}));
}

TEST(DdsTelemetry, ReaderThatJoinsLateStillGetsTheFirstSamples) {
  const int domain = test_domain(1);
  DdsTelemetry publisher(DdsOptions{domain, std::nullopt});
  for (std::uint64_t tick = 1; tick <= 5; ++tick) publisher.publish(sample_for_tick(tick), 0, 0);
  telemetry::SubscriberOptions options;
  options.domain = domain;
  telemetry::TelemetrySubscriber reader(options);
  for (std::uint64_t tick = 1; tick <= 5; ++tick) {
    const std::optional<telemetry::TelemetryRecord> record = reader.next(milliseconds(10000));
    ASSERT_TRUE(record.has_value()) << "tick " << tick << " never arrived";
    EXPECT_EQ(record->tick, tick);
  }
}

TEST(DdsTelemetry, FirmwareInfoPublishedAtStartReachesAReaderThatJoinsLater) {
  const int domain = test_domain(3);
  DdsTelemetry publisher(DdsOptions{domain, std::nullopt});
  telemetry::SubscriberOptions options;
  options.domain = domain;
  telemetry::TelemetrySubscriber reader(options);
  const auto give_up = std::chrono::steady_clock::now() + milliseconds(10000);
  while (!reader.firmware_info() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  const std::optional<telemetry::FirmwareInfoRecord> info = reader.firmware_info();
  ASSERT_TRUE(info.has_value()) << "no firmware info within 10 s on domain " << domain;
  const FirmwareVersion& version = firmware_version();
  EXPECT_EQ(info->package_version, version.package_version);
  EXPECT_EQ(info->source_revision, version.source_revision);
  EXPECT_FALSE(info->source_revision.empty());
  EXPECT_EQ(info->weights_format_versions,
            std::vector<std::uint16_t>(version.weights_format_versions.begin(),
                                       version.weights_format_versions.end()));
  EXPECT_EQ(info->actuators_format_version, version.actuators_format_version);
  EXPECT_GT(info->stamp_ns, 1600000000LL * 1000000000LL);  // a wall-clock time, not zero
}

TEST(DdsTelemetry, AProfileWithoutTheFirmwareParticipantIsRefusedByName) {
  test::TemporaryDirectory directory;
  const std::string path = directory.write("profiles.xml",
                                           "<?xml version=\"1.0\"?>\n<profiles xmlns=\"http://www."
                                           "eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
                                           "<participant profile_name=\"other\"><rtps/>"
                                           "</participant>\n</profiles>\n")
                               .string();
  try {
    DdsTelemetry publisher(DdsOptions{test_domain(2), path});
    FAIL() << "a profiles file without ep_firmware was accepted";
  } catch (const FirmwareError& error) {
    EXPECT_NE(std::string(error.what()).find("ep_firmware"), std::string::npos) << error.what();
  }
}

TEST(DdsTelemetrySecurity, AuthenticatedMonitorReceivesAndAnUnauthenticatedReaderGetsNothing) {
  test::TemporaryDirectory directory;
  const std::string pki = (directory.path() / "pki").string();
  const std::string script =
      std::string(EP_SOURCE_DIR) + "/firmware/linux/deploy/dds-security/make-test-pki.sh";
  ASSERT_EQ(std::system((script + " " + pki + " > /dev/null").c_str()), 0);
  const std::string profiles = pki + "/profiles.xml";

  const int domain = test_domain(3);
  DdsTelemetry publisher(DdsOptions{domain, profiles});
  telemetry::SubscriberOptions plain;
  plain.domain = domain;
  telemetry::TelemetrySubscriber intruder(plain);
  telemetry::SubscriberOptions secure = plain;
  secure.profile_path = profiles;
  telemetry::TelemetrySubscriber monitor(secure);

  // The authenticated monitor gets samples: the publisher and the window are working...
  const std::optional<telemetry::TelemetryRecord> record =
      publish_until_received(publisher, monitor, milliseconds(20000));
  ASSERT_TRUE(record.has_value()) << "the authenticated monitor got nothing in 20 s";
  EXPECT_EQ(record->state_name, "SAFE");
  // ...for 2 s more, while the reader without credentials, on the same domain, gets none.
  const auto until = std::chrono::steady_clock::now() + milliseconds(2000);
  std::uint64_t tick = 1000;
  while (std::chrono::steady_clock::now() < until) {
    publisher.publish(sample_for_tick(tick++), 0, 0);
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_FALSE(intruder.next(milliseconds(100)).has_value());
  EXPECT_EQ(intruder.joint_states_received(), 0u);
  EXPECT_EQ(intruder.matched_writers(), 0);
  EXPECT_GT(monitor.joint_states_received(), 0u);
}

}  // namespace
}  // namespace ep::firmware
