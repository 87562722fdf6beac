// The calibration plan's arithmetic (shared/calibration/calibration_plan.h): references start
// and end every segment at the centre, their rate is the angle's derivative, the gains ramp in,
// torques stay within the clamp, and no signal exceeds the bound the joint ranges are checked
// with.
#include "shared/calibration/calibration_plan.h"

#include <gtest/gtest.h>

#include <random>

namespace ep::calibration {
namespace {

// Two segments: a chirp on hip_l, then a multisine on every joint.
CalibrationPlan two_segment_plan() {
  CalibrationPlan plan;
  plan.control_period_us = 5000;
  plan.ramp_s = 0.5f;
  for (int joint = 0; joint < kJointCount; ++joint) {
    plan.centre_rad[std::size_t(joint)] = 0.1f * float(joint);
    plan.stiffness_nm_per_rad[std::size_t(joint)] = 10.0f;
    plan.damping_nm_s_per_rad[std::size_t(joint)] = 0.2f;
    plan.torque_limit_nm[std::size_t(joint)] = 4.0f;
  }
  plan.segment_count = 2;
  Segment& chirp = plan.segments[0];
  chirp.ticks = 800;  // 4 s
  chirp.joints[0].kind = SignalKind::chirp;
  chirp.joints[0].amplitude_rad = 0.4f;
  chirp.joints[0].start_frequency_hz = 0.2f;
  chirp.joints[0].end_frequency_hz = 3.0f;
  Segment& together = plan.segments[1];
  together.ticks = 600;
  for (JointSignal& signal : together.joints) {
    signal.kind = SignalKind::multisine;
    signal.sine_count = 3;
    signal.sines[0] = {0.1f, 0.3f, 0.0f};
    signal.sines[1] = {0.05f, 1.1f, 1.0f};
    signal.sines[2] = {0.02f, 2.3f, -2.0f};
  }
  return plan;
}

TEST(CalibrationPlan, StatesItsLengthInTicksAndSeconds) {
  const CalibrationPlan plan = two_segment_plan();
  EXPECT_EQ(plan.total_ticks(), 1400u);
  EXPECT_DOUBLE_EQ(plan.duration_s(), 7.0);
}

TEST(CalibrationPlan, EverySegmentStartsAndEndsAtTheCentre) {
  const CalibrationPlan plan = two_segment_plan();
  for (const std::uint64_t tick : {0ull, 800ull}) {
    const PlanReference reference = plan_reference(plan, tick);
    for (int joint = 0; joint < kJointCount; ++joint) {
      EXPECT_FLOAT_EQ(reference.angle_rad[std::size_t(joint)], plan.centre_rad[std::size_t(joint)]);
      EXPECT_NEAR(reference.velocity_rad_s[std::size_t(joint)], 0.0f, 1e-6f);
    }
  }
  EXPECT_EQ(plan_reference(plan, 799).segment, 0);
  EXPECT_EQ(plan_reference(plan, 800).segment, 1);
  const PlanReference after = plan_reference(plan, 1400);
  EXPECT_EQ(after.segment, -1);
  EXPECT_EQ(after.angle_rad, plan.centre_rad);
}

TEST(CalibrationPlan, TheReferencesRateIsItsAnglesDerivative) {
  const CalibrationPlan plan = two_segment_plan();
  std::mt19937_64 generator(32);
  std::uniform_int_distribution<std::uint64_t> ticks(1, 1398);
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint64_t tick = ticks(generator);
    if (tick == 799 || tick == 800) continue;  // the segments' seam
    const PlanReference before = plan_reference(plan, tick - 1);
    const PlanReference now = plan_reference(plan, tick);
    const PlanReference next = plan_reference(plan, tick + 1);
    for (int joint = 0; joint < kJointCount; ++joint) {
      const std::size_t j = std::size_t(joint);
      const float difference = (next.angle_rad[j] - before.angle_rad[j]) / (2 * 0.005f);
      EXPECT_NEAR(now.velocity_rad_s[j], difference, 0.02f + 0.01f * std::abs(difference))
          << "tick " << tick << " joint " << joint;
    }
  }
}

TEST(CalibrationPlan, GainsRampInFromZeroAndTorquesStayWithinTheClamp) {
  const CalibrationPlan plan = two_segment_plan();
  std::array<float, kJointCount> angle{}, velocity{}, torque{};
  angle.fill(-1.0f);  // far from every centre
  plan_torque(plan, 0, angle, velocity, torque);
  for (const float value : torque) EXPECT_EQ(value, 0.0f);
  // knee_l holds its centre in the first segment; 0.5 rad below it, at 0.25 s (half the ramp).
  angle[1] = plan.centre_rad[1] - 0.5f;
  plan_torque(plan, 50, angle, velocity, torque);
  EXPECT_NEAR(torque[1], 0.5f * 10.0f * 0.5f, 1e-4f);
  EXPECT_EQ(torque[2], 4.0f);  // 1.2 rad below its centre: clamped
  std::mt19937_64 generator(33);
  std::uniform_real_distribution<float> state(-3.0f, 3.0f);
  for (int trial = 0; trial < 500; ++trial) {
    for (int joint = 0; joint < kJointCount; ++joint) {
      angle[std::size_t(joint)] = state(generator);
      velocity[std::size_t(joint)] = 10.0f * state(generator);
    }
    plan_torque(plan, std::uint64_t(trial) * 3, angle, velocity, torque);
    for (int joint = 0; joint < kJointCount; ++joint) {
      EXPECT_LE(std::abs(torque[std::size_t(joint)]), plan.torque_limit_nm[std::size_t(joint)]);
    }
  }
}

TEST(CalibrationPlan, NoSignalExceedsItsBound) {
  std::mt19937_64 generator(34);
  std::uniform_real_distribution<float> amplitude(0.0f, 0.5f), frequency(0.05f, 5.0f),
      phase(-3.0f, 3.0f), time(0.0f, 30.0f);
  for (int trial = 0; trial < 100; ++trial) {
    JointSignal signal;
    signal.kind = trial % 2 ? SignalKind::chirp : SignalKind::multisine;
    signal.amplitude_rad = amplitude(generator);
    signal.start_frequency_hz = frequency(generator);
    signal.end_frequency_hz = frequency(generator);
    signal.sine_count = 1 + std::uint8_t(trial % kMaxSines);
    for (int index = 0; index < signal.sine_count; ++index) {
      signal.sines[std::size_t(index)] = {amplitude(generator), frequency(generator),
                                          phase(generator)};
    }
    const float bound = signal_bound_rad(signal);
    for (int sample = 0; sample < 50; ++sample) {
      float value = 0, rate = 0;
      evaluate_signal(signal, time(generator), 30.0f, value, rate);
      EXPECT_LE(std::abs(value), bound * (1 + 1e-6f) + 1e-7f);
    }
  }
}

}  // namespace
}  // namespace ep::calibration
