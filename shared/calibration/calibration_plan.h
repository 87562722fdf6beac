// A calibration plan: the excitation a robot on a stand plays so that its joints can be
// identified from what its drivers report. The firmware plays it (`ep-firmware --calibrate`),
// the host designs it (`ep calibration-plan`) and replays it to check a recording against it
// (`ep identify`); all three compute the same torques from this header.
//
// The robot's torso is clamped and its feet are off the ground. Every joint follows a
// reference about the plan's centre posture through a low-gain PD law computed in the
// firmware and sent as a pure torque command:
//
//   q_ref(t)  = centre + w(t) s(t)                 s: the segment's signal for the joint
//   tau(t)    = g(t) [kp (q_ref - q) + kd (q_ref' - q')], clamped to +-torque_limit
//   g(t)      = gains ramped from 0 to 1 over ramp_s from the plan's start (the legs hang where
//               the springs and gravity hold them; the reference starts at the centre)
//   w(t)      = each segment's excitation faded in and out over ramp_s (raised cosine)
//
// A segment lasts a whole number of control periods; its signal per joint is a hold (s = 0), a
// multisine (sum of A sin(2 pi f t + phase)) or a linear chirp (A sin(2 pi (f0 t + (f1 - f0)
// t^2 / 2T))). Segments marked `check` are held out of the fit: the identified model is judged
// on them. Single precision, no heap, no exceptions, no OS calls: the firmware's core runs it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "shared/motor/torque_speed_envelope.h"
#include "shared/robot/robot_layout.h"

namespace ep::calibration {

inline constexpr int kJointCount = robot::kActuatedJointCount;
inline constexpr int kMaxSegments = 16;
inline constexpr int kMaxSines = 8;         // per joint and segment
inline constexpr int kMaxNameLength = 31;   // a segment's name, without its terminating zero

enum class SignalKind : std::uint8_t { hold, multisine, chirp };

// What a segment is for: fitting the model, or judging the fitted model on data it did not see.
enum class SegmentUse : std::uint8_t { fit, check };

struct Sine {
  float amplitude_rad = 0;
  float frequency_hz = 0;
  float phase_rad = 0;
};

struct JointSignal {
  SignalKind kind = SignalKind::hold;
  std::array<Sine, kMaxSines> sines{};  // multisine: the first sine_count
  std::uint8_t sine_count = 0;
  float amplitude_rad = 0;  // chirp
  float start_frequency_hz = 0;
  float end_frequency_hz = 0;
};

struct Segment {
  std::array<char, kMaxNameLength + 1> name{};
  SegmentUse use = SegmentUse::fit;
  std::uint32_t ticks = 0;  // control periods
  std::array<JointSignal, kJointCount> joints{};
};

struct CalibrationPlan {
  std::uint32_t control_period_us = 0;
  float ramp_s = 0;
  std::array<float, kJointCount> centre_rad{};
  std::array<float, kJointCount> stiffness_nm_per_rad{};    // kp
  std::array<float, kJointCount> damping_nm_s_per_rad{};    // kd
  std::array<float, kJointCount> torque_limit_nm{};
  std::array<Segment, kMaxSegments> segments{};
  std::uint8_t segment_count = 0;

  std::uint64_t total_ticks() const {
    std::uint64_t ticks = 0;
    for (int index = 0; index < segment_count; ++index) ticks += segments[std::size_t(index)].ticks;
    return ticks;
  }
  double duration_s() const { return double(total_ticks()) * 1e-6 * double(control_period_us); }
};

// The reference of every joint at one tick: angle [rad] and its rate [rad/s].
struct PlanReference {
  std::array<float, kJointCount> angle_rad{};
  std::array<float, kJointCount> velocity_rad_s{};
  int segment = -1;  // the segment the tick falls in; -1 past the plan's end
};

inline constexpr float kTwoPi = 6.28318530717958647692f;

// The largest |s(t)| a signal can reach [rad]: what the plan's joint ranges are checked with.
inline float signal_bound_rad(const JointSignal& signal) {
  switch (signal.kind) {
    case SignalKind::hold: return 0.0f;
    case SignalKind::chirp: return std::abs(signal.amplitude_rad);
    case SignalKind::multisine: {
      float bound = 0.0f;
      for (int index = 0; index < signal.sine_count; ++index) {
        bound += std::abs(signal.sines[std::size_t(index)].amplitude_rad);
      }
      return bound;
    }
  }
  return 0.0f;
}

// s(t) and s'(t) of one signal, `time_s` into a segment of `length_s`.
inline void evaluate_signal(const JointSignal& signal, float time_s, float length_s,
                            float& value_rad, float& rate_rad_s) {
  value_rad = 0.0f;
  rate_rad_s = 0.0f;
  if (signal.kind == SignalKind::multisine) {
    for (int index = 0; index < signal.sine_count; ++index) {
      const Sine& sine = signal.sines[std::size_t(index)];
      const float omega = kTwoPi * sine.frequency_hz;
      const float phase = omega * time_s + sine.phase_rad;
      value_rad += sine.amplitude_rad * std::sin(phase);
      rate_rad_s += sine.amplitude_rad * omega * std::cos(phase);
    }
  } else if (signal.kind == SignalKind::chirp && length_s > 0.0f) {
    const float sweep_hz_per_s = (signal.end_frequency_hz - signal.start_frequency_hz) / length_s;
    const float phase = kTwoPi * (signal.start_frequency_hz * time_s +
                                  0.5f * sweep_hz_per_s * time_s * time_s);
    const float omega = kTwoPi * (signal.start_frequency_hz + sweep_hz_per_s * time_s);
    value_rad = signal.amplitude_rad * std::sin(phase);
    rate_rad_s = signal.amplitude_rad * omega * std::cos(phase);
  }
}

// The fade w(t) of a segment's excitation and its rate: a raised cosine over `ramp_s` at either
// end (the whole segment's half when it is shorter than two ramps).
inline void segment_window(float time_s, float length_s, float ramp_s, float& window,
                           float& rate_per_s) {
  window = 1.0f;
  rate_per_s = 0.0f;
  const float ramp = ramp_s < 0.5f * length_s ? ramp_s : 0.5f * length_s;
  if (!(ramp > 0.0f)) return;
  const float half_pi_per_ramp = 0.5f * kTwoPi / ramp;  // pi / ramp
  if (time_s < ramp) {
    window = 0.5f - 0.5f * std::cos(half_pi_per_ramp * time_s);
    rate_per_s = 0.5f * half_pi_per_ramp * std::sin(half_pi_per_ramp * time_s);
  } else if (time_s > length_s - ramp) {
    const float left_s = length_s - time_s;
    window = 0.5f - 0.5f * std::cos(half_pi_per_ramp * left_s);
    rate_per_s = -0.5f * half_pi_per_ramp * std::sin(half_pi_per_ramp * left_s);
  }
}

// The reference at plan tick `tick` (0: the first tick of the plan).
inline PlanReference plan_reference(const CalibrationPlan& plan, std::uint64_t tick) {
  PlanReference reference;
  reference.angle_rad = plan.centre_rad;
  const float period_s = 1e-6f * float(plan.control_period_us);
  std::uint64_t start = 0;
  for (int index = 0; index < plan.segment_count; ++index) {
    const Segment& segment = plan.segments[std::size_t(index)];
    if (tick >= start + segment.ticks) {
      start += segment.ticks;
      continue;
    }
    reference.segment = index;
    const float time_s = float(tick - start) * period_s;
    const float length_s = float(segment.ticks) * period_s;
    float window = 0, window_rate = 0;
    segment_window(time_s, length_s, plan.ramp_s, window, window_rate);
    for (int joint = 0; joint < kJointCount; ++joint) {
      float value = 0, rate = 0;
      evaluate_signal(segment.joints[std::size_t(joint)], time_s, length_s, value, rate);
      reference.angle_rad[std::size_t(joint)] += window * value;
      reference.velocity_rad_s[std::size_t(joint)] = window_rate * value + window * rate;
    }
    return reference;
  }
  return reference;
}

// The torques [N m, joint frame] the plan commands at `tick` for the joints' sensed state.
inline void plan_torque(const CalibrationPlan& plan, std::uint64_t tick,
                        const std::array<float, kJointCount>& angle_rad,
                        const std::array<float, kJointCount>& velocity_rad_s,
                        std::array<float, kJointCount>& torque_nm) {
  const PlanReference reference = plan_reference(plan, tick);
  const float time_s = float(tick) * 1e-6f * float(plan.control_period_us);
  const float gain = plan.ramp_s > 0.0f && time_s < plan.ramp_s ? time_s / plan.ramp_s : 1.0f;
  for (int joint = 0; joint < kJointCount; ++joint) {
    const std::size_t j = std::size_t(joint);
    const float torque =
        gain * (plan.stiffness_nm_per_rad[j] * (reference.angle_rad[j] - angle_rad[j]) +
                plan.damping_nm_s_per_rad[j] * (reference.velocity_rad_s[j] - velocity_rad_s[j]));
    const float limit = plan.torque_limit_nm[j];
    torque_nm[j] = torque > limit ? limit : (torque < -limit ? -limit : torque);
  }
}

// What the robot commands at `tick`: the plan's torque within each motor's torque-speed
// envelope at its sensed velocity, as the firmware sends it and a host replays it.
inline void plan_command(const CalibrationPlan& plan, std::uint64_t tick,
                         const std::array<motor::TorqueSpeedLimits<float>, kJointCount>& limits,
                         const std::array<float, kJointCount>& angle_rad,
                         const std::array<float, kJointCount>& velocity_rad_s,
                         std::array<float, kJointCount>& torque_nm) {
  plan_torque(plan, tick, angle_rad, velocity_rad_s, torque_nm);
  for (std::size_t joint = 0; joint < std::size_t(kJointCount); ++joint) {
    torque_nm[joint] =
        motor::deliverable_torque_nm(limits[joint], torque_nm[joint], velocity_rad_s[joint]);
  }
}

}  // namespace ep::calibration
