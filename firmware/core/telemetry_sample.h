// One tick as telemetry reports it (docs/design.md 8.8: tick, state, fault cause, overruns,
// jitter, neuron activation, commands), filled on the loop thread and carried out through the
// SPSC queue. Plain data, fixed size.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/core/firmware_core.h"

namespace ep::firmware {

struct TelemetrySample {
  std::uint64_t tick = 0;
  std::int64_t time_ns = 0;  // CLOCK_MONOTONIC at the tick
  State state = State::boot;
  SafeCause cause = SafeCause::none;
  Mode mode = Mode::control;
  std::uint32_t overruns = 0;      // ticks that started after their deadline, so far
  std::int32_t jitter_ns = 0;      // this tick's start minus its deadline
  std::array<float, kJointCount> angle_rad{};
  std::array<float, kJointCount> velocity_rad_s{};
  std::array<float, kJointCount> measured_torque_nm{};
  std::array<float, kJointCount> commanded_torque_nm{};
  float neuron_activation = 0;  // the first hidden neuron, in [-1, 1]
  std::uint8_t saturated_joints = 0;
  // Bit j set: joint j's angle, velocity and torque are a measurement, its motor's newest reply
  // no older than the watchdog allows. Clear: never replied, or silent; its values say nothing.
  std::uint8_t measured_joints = 0;
  BusCounters bus{};  // since start
};

// The core's view of this tick; timing fields are the caller's.
inline TelemetrySample telemetry_sample(const FirmwareCore& core) {
  TelemetrySample sample;
  sample.tick = core.ticks();
  sample.state = core.state();
  sample.cause = core.cause();
  sample.mode = core.mode();
  sample.bus = core.bus_counters();
  for (int joint = 0; joint < kJointCount; ++joint) {
    const JointFeedback& feedback = core.feedback()[std::size_t(joint)];
    sample.angle_rad[std::size_t(joint)] = feedback.angle_rad;
    sample.velocity_rad_s[std::size_t(joint)] = feedback.velocity_rad_s;
    sample.measured_torque_nm[std::size_t(joint)] = feedback.torque_nm;
    sample.commanded_torque_nm[std::size_t(joint)] = core.commanded_torque_nm()[std::size_t(joint)];
    if (feedback.received && core.ticks() - feedback.tick <= core.config().feedback_timeout_ticks) {
      sample.measured_joints = std::uint8_t(sample.measured_joints | (1u << joint));
    }
  }
  const fixed::ControllerWeights* weights = core.weights();
  if (weights != nullptr && weights->layer_count > 1 &&
      weights->layers[0].activation == fixed::LayerActivation::tanh) {
    sample.neuron_activation = float(core.controller_step().activations[0][0]) / 32768.0f;
  }
  sample.saturated_joints = core.controller_step().saturated_joints;
  return sample;
}

}  // namespace ep::firmware
