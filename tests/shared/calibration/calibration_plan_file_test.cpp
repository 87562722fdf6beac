// The calibration plan file (shared/calibration/calibration_plan_file.h) and the check of a plan
// against the weights (shared/calibration/plan_fit.h): a full plan reads to what it says, and
// every bad key or value is refused with its name.
#include "shared/calibration/calibration_plan_file.h"

#include <gtest/gtest.h>

#include <string>

#include "shared/calibration/plan_fit.h"

namespace ep::calibration {
namespace {

const std::string kPlan = R"({
  "format": "ep-calibration-plan", "version": 1, "control_period_us": 5000, "ramp_s": 0.5,
  "centre_rad": [0, -0.1, -0.1, 0, -0.1, -0.1],
  "stiffness_nm_per_rad": [5, 5, 8, 5, 5, 8],
  "damping_nm_s_per_rad": [0.1, 0.1, 0.2, 0.1, 0.1, 0.2],
  "torque_limit_nm": [6, 6, 6, 6, 6, 6],
  "duration_s": 6.5,
  "segments": [
    {"name": "settle", "use": "fit", "duration_s": 1.5, "joints": {}},
    {"name": "hips", "use": "fit", "duration_s": 3,
     "joints": {"hip_l": {"chirp": {"amplitude_rad": 0.4, "start_frequency_hz": 0.2,
                                    "end_frequency_hz": 3}}}},
    {"name": "check", "use": "check", "duration_s": 2,
     "joints": {"ankle_r": {"multisine": [{"amplitude_rad": 0.1, "frequency_hz": 0.7,
                                           "phase_rad": 0.5},
                                          {"amplitude_rad": 0.05, "frequency_hz": 1.9,
                                           "phase_rad": -1}]}}}
  ]
})";

// The message of a refused plan; "" when it was accepted.
std::string error_of(const std::string& text) {
  CalibrationPlan plan;
  const PlanFileResult result = parse_calibration_plan(text, plan);
  return result.ok ? "" : result.message.data();
}

// kPlan with the first `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = kPlan;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CalibrationPlanFile, ReadsEveryKeyToWhatItSays) {
  CalibrationPlan plan;
  ASSERT_TRUE(parse_calibration_plan(kPlan, plan).ok) << error_of(kPlan);
  EXPECT_EQ(plan.control_period_us, 5000u);
  EXPECT_FLOAT_EQ(plan.ramp_s, 0.5f);
  EXPECT_FLOAT_EQ(plan.centre_rad[1], -0.1f);
  EXPECT_FLOAT_EQ(plan.stiffness_nm_per_rad[2], 8.0f);
  EXPECT_FLOAT_EQ(plan.damping_nm_s_per_rad[5], 0.2f);
  EXPECT_FLOAT_EQ(plan.torque_limit_nm[0], 6.0f);
  ASSERT_EQ(plan.segment_count, 3);
  EXPECT_STREQ(plan.segments[0].name.data(), "settle");
  EXPECT_EQ(plan.segments[0].ticks, 300u);
  EXPECT_EQ(plan.segments[0].joints[0].kind, SignalKind::hold);
  const JointSignal& chirp = plan.segments[1].joints[0];
  EXPECT_EQ(chirp.kind, SignalKind::chirp);
  EXPECT_FLOAT_EQ(chirp.amplitude_rad, 0.4f);
  EXPECT_FLOAT_EQ(chirp.end_frequency_hz, 3.0f);
  EXPECT_EQ(plan.segments[2].use, SegmentUse::check);
  const JointSignal& multisine = plan.segments[2].joints[5];
  EXPECT_EQ(multisine.kind, SignalKind::multisine);
  ASSERT_EQ(multisine.sine_count, 2);
  EXPECT_FLOAT_EQ(multisine.sines[1].frequency_hz, 1.9f);
  EXPECT_FLOAT_EQ(multisine.sines[1].phase_rad, -1.0f);
  EXPECT_EQ(plan.total_ticks(), 1300u);
}

TEST(CalibrationPlanFile, RefusesBadPlansNamingTheKey) {
  const std::pair<std::string, std::string> cases[] = {
      {edited("\"ep-calibration-plan\"", "\"ep-actuators\""), "format"},
      {edited("\"version\": 1", "\"version\": 2"), "version"},
      {edited("\"ramp_s\": 0.5,", ""), "ramp_s: is missing"},
      {edited("[6, 6, 6, 6, 6, 6]", "[6, 6, 6, 6, 6]"), "torque_limit_nm: must list 6"},
      {edited("[6, 6, 6, 6, 6, 6]", "[6, 6, 6, 0, 6, 6]"), "torque_limit_nm: values must be above 0"},
      {edited("\"ramp_s\": 0.5", "\"ramp_s\": \"half\""), "ramp_s: must be a number"},
      {edited("\"control_period_us\": 5000", "\"control_period_us\": 5000.5"), "control_period_us"},
      {edited("\"duration_s\": 1.5", "\"duration_s\": 1.5001"),
       "segments[0].duration_s: must be a whole number of control periods"},
      {edited("\"duration_s\": 6.5", "\"duration_s\": 7"), "duration_s: differs"},
      {edited("\"hip_l\"", "\"elbow_l\""), "segments[1].joints.elbow_l"},
      {edited("\"use\": \"check\"", "\"use\": \"later\""), "segments[2].use"},
      {edited("\"chirp\"", "\"square\""), "segments[1].joints.hip_l.square"},
      {edited("\"amplitude_rad\": 0.4", "\"amplitude_rad\": -0.4"),
       "segments[1].joints.hip_l.amplitude_rad: must lie"},
      {edited("\"phase_rad\": 0.5", "\"phase\": 0.5"), "segments[2].joints.ankle_r.phase"},
      {edited("\"ramp_s\": 0.5", "\"ramp_s\": 0.5, \"speed\": 1"), "speed: unknown key"},
      {edited("\"ramp_s\": 0.5", "\"ramp_s\": 0.5.5"), "not valid JSON"},
      {kPlan.substr(0, kPlan.size() / 2), "not valid JSON"},
  };
  for (const auto& [text, named] : cases) {
    const std::string message = error_of(text);
    EXPECT_NE(message.find(named), std::string::npos) << "expected '" << named << "', got '"
                                                      << message << "'";
  }
}

TEST(CalibrationPlanFile, RefusesMoreSegmentsOrSinesThanAPlanHolds) {
  std::string segments;
  for (int index = 0; index < kMaxSegments + 1; ++index) {
    segments += std::string(index ? "," : "") + R"({"duration_s": 1})";
  }
  const std::string many = kPlan.substr(0, kPlan.find("\"duration_s\": 6.5")) +
                           "\"segments\": [" + segments + "]}";
  EXPECT_NE(error_of(many).find("more than the 16 segments"), std::string::npos) << error_of(many);
  std::string sines;
  for (int index = 0; index < kMaxSines + 1; ++index) {
    sines += std::string(index ? "," : "") +
             R"({"amplitude_rad": 0.01, "frequency_hz": 1, "phase_rad": 0})";
  }
  const std::string crowded = edited(
      R"([{"amplitude_rad": 0.1, "frequency_hz": 0.7,
                                           "phase_rad": 0.5},
                                          {"amplitude_rad": 0.05, "frequency_hz": 1.9,
                                           "phase_rad": -1}])",
      "[" + sines + "]");
  EXPECT_NE(error_of(crowded).find("more than the 8 sines"), std::string::npos)
      << error_of(crowded);
}

fixed::ControllerWeights weights_with_limits(float peak_nm, float range_rad) {
  fixed::ControllerWeights weights;
  weights.control_period_us = 5000;
  weights.input_scale = {16384, -28};    // 2^14 * 2^-28 = 2^-14 rad a step
  weights.torque_scale = {16384, -25};   // 2^-11 N m a step
  for (fixed::JointActuator& actuator : weights.actuators) {
    actuator.torque_limit = std::int16_t(peak_nm * 2048.0f);
    actuator.position_min = std::int16_t(-range_rad * 16384.0f);
    actuator.position_max = std::int16_t(range_rad * 16384.0f);
    actuator.no_load_speed_rad_s = 30.0f;
  }
  return weights;
}

TEST(PlanFit, APlanWithinTheWeightsFits) {
  CalibrationPlan plan;
  ASSERT_TRUE(parse_calibration_plan(kPlan, plan).ok);
  EXPECT_TRUE(check_plan_fit(plan, weights_with_limits(12.0f, 1.0f)).fits());
}

TEST(PlanFit, NamesTheFieldThatLeavesTheWeightsEnvelopeOrRanges) {
  CalibrationPlan plan;
  ASSERT_TRUE(parse_calibration_plan(kPlan, plan).ok);
  std::array<char, 200> text{};
  const PlanFit torque = check_plan_fit(plan, weights_with_limits(5.0f, 1.0f));
  ASSERT_FALSE(torque.fits());
  describe_plan_fit(torque, text);
  EXPECT_NE(std::string(text.data()).find("torque_limit_nm: hip_l's 6 N m exceeds"),
            std::string::npos) << text.data();
  // hip_l's chirp reaches 0.4 rad from its centre 0.
  const PlanFit range = check_plan_fit(plan, weights_with_limits(12.0f, 0.35f));
  ASSERT_FALSE(range.fits());
  describe_plan_fit(range, text);
  EXPECT_NE(std::string(text.data()).find("segments[1].joints.hip_l"), std::string::npos)
      << text.data();
  fixed::ControllerWeights faster = weights_with_limits(12.0f, 1.0f);
  faster.control_period_us = 2500;
  const PlanFit period = check_plan_fit(plan, faster);
  ASSERT_FALSE(period.fits());
  describe_plan_fit(period, text);
  EXPECT_NE(std::string(text.data()).find("control_period_us"), std::string::npos) << text.data();
}

}  // namespace
}  // namespace ep::calibration
