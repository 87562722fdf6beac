// ep-firmware refuses, before it touches a bus, what it must not run: an actuators file whose
// drivers cannot carry the weights' limits, a weights or actuators file of an older format.
// Each gets exit status 2 and a message that names the field or the version. And it says what
// it is (--version) without any file or bus.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "shared/weights/weights_file.h"
#include "tests/support/constant_torque_weights.h"
#include "tests/support/random_weights.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep::firmware {
namespace {

class EpFirmwareCli : public ::testing::Test {
 protected:
  EpFirmwareCli() {
    const fixed::ControllerWeights weights = test::constant_torque_weights(1.0f);  // 12 N m peak
    std::vector<std::uint8_t> bytes(weights::kMaxFileSize);
    bytes.resize(weights::write_weights(weights, false, bytes));
    weights_bytes_ = bytes;
    weights_path_ = write_weights(bytes);
  }

  std::string write_weights(const std::vector<std::uint8_t>& bytes) {
    return directory_.write("controller.epw", std::string(bytes.begin(), bytes.end())).string();
  }

  // ep-firmware with these weights and actuators file on an interface that does not exist: a
  // run that got past the checks would fail on the bus instead, with another message.
  test::ProgramRun run(const std::string& actuators_json) {
    const auto actuators = directory_.write("actuators.json", actuators_json);
    return test::run_program(EP_FIRMWARE_PROGRAM, "--weights " + weights_path_ +
                                                      " --actuators " + actuators.string() +
                                                      " --can ep-no-such-can --no-dds");
  }

  test::TemporaryDirectory directory_;
  std::vector<std::uint8_t> weights_bytes_;
  std::string weights_path_;
};

constexpr const char* kHeader = R"({"format": "ep-actuators", "version": 2)";

TEST_F(EpFirmwareCli, RefusesDriversWhoseTorqueRangeCannotCarryThePeakTorque) {
  const test::ProgramRun result = run(std::string(kHeader) + R"(, "ranges": {"torque_nm": [-8, 8]}})");
  EXPECT_EQ(result.exit_code, 2) << result.error;
  EXPECT_NE(result.error.find("ranges.torque_nm"), std::string::npos) << result.error;
  EXPECT_NE(result.error.find("refusing to start"), std::string::npos) << result.error;
}

TEST_F(EpFirmwareCli, RefusesDriversThatCannotReportTheNoLoadSpeed) {
  const test::ProgramRun result =
      run(std::string(kHeader) + R"(, "ranges": {"velocity_rad_s": [-20, 20]}})");
  EXPECT_EQ(result.exit_code, 2) << result.error;
  EXPECT_NE(result.error.find("ranges.velocity_rad_s"), std::string::npos) << result.error;
}

TEST_F(EpFirmwareCli, DriversThatFitGetPastTheChecksToTheBus) {
  const test::ProgramRun result = run(std::string(kHeader) + "}");
  EXPECT_EQ(result.exit_code, 2) << result.error;
  EXPECT_EQ(result.error.find("refusing"), std::string::npos) << result.error;
  // The bus is what stops it: the missing interface, or a kernel without SocketCAN.
  EXPECT_TRUE(result.error.find("ep-no-such-can") != std::string::npos ||
              result.error.find("SocketCAN") != std::string::npos)
      << result.error;
}

TEST_F(EpFirmwareCli, RefusesAVersionOneActuatorsFileAndSaysWhy) {
  const test::ProgramRun result =
      run(R"({"format": "ep-actuators", "version": 1, "no_load_speed_rad_s": [38, 38, 38, 38, 38, 38]})");
  EXPECT_EQ(result.exit_code, 2) << result.error;
  EXPECT_NE(result.error.find("weights file"), std::string::npos) << result.error;
}

TEST_F(EpFirmwareCli, RefusesAFormatOneWeightsFileNamingTheVersion) {
  std::vector<std::uint8_t> old = weights_bytes_;
  old[8] = 1;  // the version field, and the CRC of a file written as version 1
  test::reseal(old);
  weights_path_ = write_weights(old);
  const test::ProgramRun result = run(std::string(kHeader) + "}");
  EXPECT_EQ(result.exit_code, 2) << result.error;
  EXPECT_NE(result.error.find("format version 1"), std::string::npos) << result.error;
}

TEST_F(EpFirmwareCli, VersionNamesThePackageTheSourceAndTheFormatsItReads) {
  const test::ProgramRun result = test::run_program(EP_FIRMWARE_PROGRAM, "--version");
  EXPECT_EQ(result.exit_code, 0) << result.error;
  EXPECT_EQ(result.out.rfind(std::string("ep-firmware ") + EP_PROJECT_VERSION + "\n", 0), 0u)
      << result.out;
  EXPECT_NE(result.out.find("source revision: "), std::string::npos) << result.out;
  EXPECT_EQ(result.out.find("source revision: \n"), std::string::npos) << result.out;
  EXPECT_NE(
      result.out.find("weights file formats: " + std::to_string(weights::kFormatVersion) + "\n"),
      std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("actuators file format: 2\n"), std::string::npos) << result.out;
}

// A plan for the constant-torque weights (+-1 rad, 12 N m peak, 5 ms) with `edit` applied.
std::string plan_text(const std::string& torque_limits, const std::string& amplitude) {
  return R"({"format": "ep-calibration-plan", "version": 1, "control_period_us": 5000,
    "ramp_s": 0.5, "centre_rad": [0, 0, 0, 0, 0, 0], "stiffness_nm_per_rad": [5, 5, 5, 5, 5, 5],
    "damping_nm_s_per_rad": [0.1, 0.1, 0.1, 0.1, 0.1, 0.1], "torque_limit_nm": )" +
         torque_limits + R"(, "segments": [{"name": "knees", "duration_s": 2, "joints":
    {"knee_r": {"chirp": {"amplitude_rad": )" + amplitude +
         R"(, "start_frequency_hz": 0.2, "end_frequency_hz": 2}}}}]})";
}

TEST_F(EpFirmwareCli, RefusesACalibrationPlanThatLeavesTheWeightsEnvelopeOrRanges) {
  const auto actuators = directory_.write("actuators.json", std::string(kHeader) + "}");
  const auto attempt = [&](const std::string& plan) {
    const auto path = directory_.write("plan.json", plan);
    return test::run_program(EP_FIRMWARE_PROGRAM,
                             "--weights " + weights_path_ + " --actuators " + actuators.string() +
                                 " --calibrate " + path.string() + " --can ep-no-such-can --no-dds");
  };
  const test::ProgramRun torque = attempt(plan_text("[6, 6, 6, 6, 13, 6]", "0.3"));
  EXPECT_EQ(torque.exit_code, 2) << torque.error;
  EXPECT_NE(torque.error.find("torque_limit_nm: knee_r's 13 N m exceeds"), std::string::npos)
      << torque.error;
  const test::ProgramRun range = attempt(plan_text("[6, 6, 6, 6, 6, 6]", "1.5"));
  EXPECT_EQ(range.exit_code, 2) << range.error;
  EXPECT_NE(range.error.find("segments[0].joints.knee_r"), std::string::npos) << range.error;
  const test::ProgramRun malformed = attempt(R"({"format": "ep-calibration-plan", "version": 1})");
  EXPECT_EQ(malformed.exit_code, 2) << malformed.error;
  EXPECT_NE(malformed.error.find("control_period_us: is missing"), std::string::npos)
      << malformed.error;
  // A plan that fits gets past every check to the bus, which does not exist here (or, on a
  // kernel without SocketCAN, cannot be opened at all).
  const test::ProgramRun fitting = attempt(plan_text("[6, 6, 6, 6, 6, 6]", "0.3"));
  EXPECT_EQ(fitting.exit_code, 2) << fitting.error;
  EXPECT_EQ(fitting.error.find("calibration plan"), std::string::npos) << fitting.error;
  EXPECT_TRUE(fitting.error.find("ep-no-such-can") != std::string::npos ||
              fitting.error.find("SocketCAN") != std::string::npos)
      << fitting.error;
}

}  // namespace
}  // namespace ep::firmware
