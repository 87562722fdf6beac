// The calibration plan file (JSON; shared/calibration/calibration_plan.h): what `ep
// calibration-plan` writes and `ep-firmware --calibrate` and `ep identify` read.
//
//   {
//     "format": "ep-calibration-plan", "version": 1,
//     "control_period_us": 5000,             the weights' control period
//     "ramp_s": 0.5,                          gains and each segment's excitation fade in
//     "centre_rad": [6],                      the posture the references move about
//     "stiffness_nm_per_rad": [6],            kp of the PD law, per joint, >= 0
//     "damping_nm_s_per_rad": [6],            kd, >= 0
//     "torque_limit_nm": [6],                 the plan's torque clamp, > 0
//     "duration_s": 96.0,                     optional: the plan's length, checked if given
//     "segments": [
//       {"name": "hips", "use": "fit", "duration_s": 16.0,
//        "joints": {"hip_l": {"chirp": {"amplitude_rad": 0.4, "start_frequency_hz": 0.2,
//                                        "end_frequency_hz": 3.0}},
//                   "knee_l": {"multisine": [{"amplitude_rad": 0.1, "frequency_hz": 0.7,
//                                             "phase_rad": 0.0}, ...]}}},
//       ...                                   joints not named hold the centre
//     ]
//   }
//
// Joints are named hip_l knee_l ankle_l hip_r knee_r ankle_r; lists of 6 are in that order.
// Strict: unknown keys, a missing key, a value of the wrong type or outside its range, a
// segment that is not a whole number of control periods, and more segments or sines than the
// plan can hold are refused with the key's name. No heap, no exceptions.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string_view>

#include "shared/calibration/calibration_plan.h"
#include "shared/util/json_reader.h"

namespace ep::calibration {

inline constexpr std::string_view kPlanFormat = "ep-calibration-plan";
inline constexpr int kPlanFileVersion = 1;
// A plan file holds at most 16 segments of 6 joints of 8 sines: far below this.
inline constexpr std::size_t kMaxPlanFileBytes = 1 << 18;
// The longest plan and segment the firmware plays [s], and the highest frequency [Hz].
inline constexpr double kMaxPlanDurationS = 3600.0;
inline constexpr double kMaxFrequencyHz = 50.0;
inline constexpr double kMaxAmplitudeRad = 3.2;
inline constexpr double kMaxTorqueNm = 1000.0;

struct PlanFileResult {
  bool ok = true;
  std::array<char, 200> message{};  // when not ok: the key and the problem
  std::size_t offset = 0;           // byte of the text where it was found
};

namespace detail {

class PlanFileParser {
 public:
  explicit PlanFileParser(std::string_view text) : reader_(text) {}

  PlanFileResult parse(CalibrationPlan& plan) {
    plan = CalibrationPlan{};
    // Which required keys were seen; the segments' durations in seconds until the period is
    // known (it may come after them).
    bool format = false, version = false, period = false, ramp = false, centre = false;
    bool stiffness = false, damping = false, limit = false, segments = false;
    double stated_duration_s = -1;
    std::string_view key;
    if (reader_.begin_object()) {
      while (ok() && reader_.next_member(key)) {
        if (key == "format") {
          std::string_view text;
          if (string_value("format", text) && text != kPlanFormat) {
            refuse("format", "must be \"ep-calibration-plan\"");
          }
          format = true;
        } else if (key == "version") {
          double value = 0;
          if (number("version", value, 1, 1e9) && value != kPlanFileVersion) {
            refuse("version", "must be 1 (this program reads version 1 calibration plans)");
          }
          version = true;
        } else if (key == "control_period_us") {
          double value = 0;
          if (integer("control_period_us", value, 100, 1e6)) {
            plan.control_period_us = std::uint32_t(value);
          }
          period = true;
        } else if (key == "ramp_s") {
          double value = 0;
          if (number("ramp_s", value, 0, 60)) plan.ramp_s = float(value);
          ramp = true;
        } else if (key == "centre_rad") {
          six("centre_rad", plan.centre_rad, -kMaxAmplitudeRad, kMaxAmplitudeRad, false);
          centre = true;
        } else if (key == "stiffness_nm_per_rad") {
          six("stiffness_nm_per_rad", plan.stiffness_nm_per_rad, 0, 1e4, false);
          stiffness = true;
        } else if (key == "damping_nm_s_per_rad") {
          six("damping_nm_s_per_rad", plan.damping_nm_s_per_rad, 0, 1e3, false);
          damping = true;
        } else if (key == "torque_limit_nm") {
          six("torque_limit_nm", plan.torque_limit_nm, 0, kMaxTorqueNm, true);
          limit = true;
        } else if (key == "duration_s") {
          number("duration_s", stated_duration_s, 0, kMaxPlanDurationS);
        } else if (key == "segments") {
          read_segments(plan);
          segments = true;
        } else {
          refuse_key("", key, "unknown key");
        }
      }
      if (ok()) reader_.finish();
    }
    if (ok() && reader_.failed()) refuse_syntax();
    const char* missing = !format      ? "format"
                          : !version   ? "version"
                          : !period    ? "control_period_us"
                          : !ramp      ? "ramp_s"
                          : !centre    ? "centre_rad"
                          : !stiffness ? "stiffness_nm_per_rad"
                          : !damping   ? "damping_nm_s_per_rad"
                          : !limit     ? "torque_limit_nm"
                          : !segments  ? "segments"
                                       : nullptr;
    if (ok() && missing) refuse(missing, "is missing");
    if (ok()) whole_periods(plan);
    if (ok() && plan.duration_s() > kMaxPlanDurationS) {
      refuse("segments", "last longer than the 3600 s a plan may");
    }
    if (ok() && stated_duration_s >= 0 &&
        std::abs(stated_duration_s - plan.duration_s()) > 0.5e-6 * plan.control_period_us) {
      refuse("duration_s", "differs from the sum of the segments' durations");
    }
    return result_;
  }

 private:
  bool ok() const { return result_.ok; }

  void refuse(std::string_view key, const char* problem) {
    if (!result_.ok) return;
    // A syntax error found on the way is what is wrong with the text, not the key's value.
    if (reader_.failed()) {
      refuse_syntax();
      return;
    }
    result_.ok = false;
    result_.offset = reader_.offset();
    std::snprintf(result_.message.data(), result_.message.size(), "%.*s: %s", int(key.size()),
                  key.data(), problem);
  }

  // A key below `prefix` (e.g. "segments[2].joints.hip_l"), named in full.
  using FullName = std::array<char, 120>;
  static FullName full_name(std::string_view prefix, std::string_view key) {
    FullName full{};
    if (prefix.empty()) {
      std::snprintf(full.data(), full.size(), "%.*s", int(key.size()), key.data());
    } else {
      std::snprintf(full.data(), full.size(), "%.*s.%.*s", int(prefix.size()), prefix.data(),
                    int(key.size()), key.data());
    }
    return full;
  }

  void refuse_key(std::string_view prefix, std::string_view key, const char* problem) {
    refuse(full_name(prefix, key).data(), problem);
  }

  void refuse_syntax() {
    result_.ok = false;
    result_.offset = reader_.error_offset();
    std::snprintf(result_.message.data(), result_.message.size(), "not valid JSON: %s at byte %zu",
                  reader_.error(), reader_.error_offset());
  }

  bool string_value(std::string_view key, std::string_view& value) {
    if (reader_.peek() != util::JsonReader::Kind::string) {
      refuse(key, "must be a string");
      return false;
    }
    return reader_.read_string(value);
  }

  // A number within [least, most]; names the range when it is not.
  bool number(std::string_view key, double& value, double least, double most) {
    if (reader_.peek() != util::JsonReader::Kind::number) {
      refuse(key, "must be a number");
      return false;
    }
    if (!reader_.read_number(value)) return false;
    if (!(value >= least && value <= most)) {
      std::array<char, 80> problem{};
      std::snprintf(problem.data(), problem.size(), "must lie from %g to %g", least, most);
      refuse(key, problem.data());
      return false;
    }
    return true;
  }

  bool integer(std::string_view key, double& value, double least, double most) {
    if (!number(key, value, least, most)) return false;
    if (value != std::floor(value)) {
      refuse(key, "must be an integer");
      return false;
    }
    return true;
  }

  // Exactly 6 numbers within [least, most]; `positive`: above 0 as well.
  void six(std::string_view key, std::array<float, kJointCount>& values, double least,
           double most, bool positive) {
    if (reader_.peek() != util::JsonReader::Kind::array || !reader_.begin_array()) {
      refuse(key, "must list 6 values (hip_l knee_l ankle_l hip_r knee_r ankle_r)");
      return;
    }
    std::size_t seen = 0;
    while (ok() && reader_.next_element()) {
      double value = 0;
      if (!number(key, value, least, most)) return;
      if (positive && !(value > 0)) {
        refuse(key, "values must be above 0");
        return;
      }
      if (seen < values.size()) values[seen] = float(value);
      ++seen;
    }
    if (ok() && !reader_.failed() && seen != values.size()) {
      refuse(key, "must list 6 values (hip_l knee_l ankle_l hip_r knee_r ankle_r)");
    }
  }

  void read_segments(CalibrationPlan& plan) {
    if (reader_.peek() != util::JsonReader::Kind::array || !reader_.begin_array()) {
      refuse("segments", "must be an array of segments");
      return;
    }
    while (ok() && reader_.next_element()) {
      if (plan.segment_count >= kMaxSegments) {
        refuse("segments", "holds more than the 16 segments a plan may");
        return;
      }
      read_segment(plan.segments[plan.segment_count], plan.segment_count);
      ++plan.segment_count;
    }
    if (ok() && plan.segment_count == 0) refuse("segments", "must hold at least one segment");
  }

  void read_segment(Segment& segment, int index) {
    std::array<char, 24> prefix{};
    std::snprintf(prefix.data(), prefix.size(), "segments[%d]", index);
    const std::string_view where(prefix.data());
    if (reader_.peek() != util::JsonReader::Kind::object || !reader_.begin_object()) {
      refuse(where, "must be an object");
      return;
    }
    bool duration = false;
    std::string_view key;
    while (ok() && reader_.next_member(key)) {
      if (key == "name") {
        std::string_view name;
        if (!string_value(full_name(where, key).data(), name)) return;
        if (name.size() > std::size_t(kMaxNameLength)) {
          refuse_key(where, key, "is longer than 31 characters");
          return;
        }
        for (std::size_t at = 0; at < name.size(); ++at) segment.name[at] = name[at];
      } else if (key == "use") {
        std::string_view use;
        if (!string_value(full_name(where, key).data(), use)) return;
        if (use == "fit") {
          segment.use = SegmentUse::fit;
        } else if (use == "check") {
          segment.use = SegmentUse::check;
        } else {
          refuse_key(where, key, "must be \"fit\" or \"check\"");
        }
      } else if (key == "duration_s") {
        double seconds = 0;
        if (!number(full_name(where, key).data(), seconds, 0, kMaxPlanDurationS)) return;
        if (!(seconds > 0)) {
          refuse_key(where, key, "must be above 0");
          return;
        }
        // In microseconds until the period is known: whole_periods() divides.
        segment.ticks = std::uint32_t(std::llround(seconds * 1e6));
        duration = true;
      } else if (key == "joints") {
        read_joints(segment, where);
      } else {
        refuse_key(where, key, "unknown key");
      }
    }
    if (ok() && !duration) refuse_key(where, "duration_s", "is missing");
  }

  void read_joints(Segment& segment, std::string_view segment_name) {
    const FullName joints_name = full_name(segment_name, "joints");
    const std::string_view where(joints_name.data());
    if (reader_.peek() != util::JsonReader::Kind::object || !reader_.begin_object()) {
      refuse(where, "must be an object of joints");
      return;
    }
    std::array<bool, kJointCount> seen{};
    std::string_view key;
    while (ok() && reader_.next_member(key)) {
      int joint = -1;
      for (int index = 0; index < kJointCount; ++index) {
        if (robot::kActuatedJointNames[std::size_t(index)] == key) joint = index;
      }
      if (joint < 0) {
        refuse_key(where, key, "is no joint (hip_l knee_l ankle_l hip_r knee_r ankle_r)");
        return;
      }
      if (seen[std::size_t(joint)]) {
        refuse_key(where, key, "is given twice");
        return;
      }
      seen[std::size_t(joint)] = true;
      read_signal(segment.joints[std::size_t(joint)], full_name(where, key));
    }
  }

  void read_signal(JointSignal& signal, const FullName& signal_name) {
    const std::string_view name(signal_name.data());
    if (reader_.peek() != util::JsonReader::Kind::object || !reader_.begin_object()) {
      refuse(name, "must be {\"chirp\": {...}} or {\"multisine\": [...]}");
      return;
    }
    std::string_view key;
    bool any = false;
    while (ok() && reader_.next_member(key)) {
      if (any) {
        refuse(name, "must hold one signal, chirp or multisine");
        return;
      }
      any = true;
      if (key == "chirp") {
        signal.kind = SignalKind::chirp;
        read_chirp(signal, name);
      } else if (key == "multisine") {
        signal.kind = SignalKind::multisine;
        read_multisine(signal, name);
      } else {
        refuse_key(name, key, "unknown signal (chirp or multisine)");
      }
    }
    if (ok() && !any) refuse(name, "must hold one signal, chirp or multisine");
  }

  void read_chirp(JointSignal& signal, std::string_view name) {
    if (reader_.peek() != util::JsonReader::Kind::object || !reader_.begin_object()) {
      refuse_key(name, "chirp", "must be an object");
      return;
    }
    bool amplitude = false, start = false, end = false;
    std::string_view key;
    double value = 0;
    while (ok() && reader_.next_member(key)) {
      if (key == "amplitude_rad") {
        if (number(full_name(name, key).data(), value, 0, kMaxAmplitudeRad)) signal.amplitude_rad = float(value);
        amplitude = true;
      } else if (key == "start_frequency_hz") {
        if (number(full_name(name, key).data(), value, 0, kMaxFrequencyHz)) {
          signal.start_frequency_hz = float(value);
        }
        start = true;
      } else if (key == "end_frequency_hz") {
        if (number(full_name(name, key).data(), value, 0, kMaxFrequencyHz)) {
          signal.end_frequency_hz = float(value);
        }
        end = true;
      } else {
        refuse_key(name, key, "unknown key of a chirp");
      }
    }
    const char* missing = !amplitude ? "amplitude_rad"
                          : !start   ? "start_frequency_hz"
                          : !end     ? "end_frequency_hz"
                                     : nullptr;
    if (ok() && missing) refuse_key(name, missing, "is missing");
  }

  void read_multisine(JointSignal& signal, std::string_view name) {
    if (reader_.peek() != util::JsonReader::Kind::array || !reader_.begin_array()) {
      refuse_key(name, "multisine", "must be an array of sines");
      return;
    }
    while (ok() && reader_.next_element()) {
      if (signal.sine_count >= kMaxSines) {
        refuse_key(name, "multisine", "holds more than the 8 sines a joint may");
        return;
      }
      Sine& sine = signal.sines[signal.sine_count++];
      if (reader_.peek() != util::JsonReader::Kind::object || !reader_.begin_object()) {
        refuse_key(name, "multisine", "entries must be objects");
        return;
      }
      bool amplitude = false, frequency = false, phase = false;
      std::string_view key;
      double value = 0;
      while (ok() && reader_.next_member(key)) {
        if (key == "amplitude_rad") {
          if (number(full_name(name, key).data(), value, 0, kMaxAmplitudeRad)) sine.amplitude_rad = float(value);
          amplitude = true;
        } else if (key == "frequency_hz") {
          if (number(full_name(name, key).data(), value, 0, kMaxFrequencyHz)) sine.frequency_hz = float(value);
          frequency = true;
        } else if (key == "phase_rad") {
          if (number(full_name(name, key).data(), value, -7, 7)) sine.phase_rad = float(value);
          phase = true;
        } else {
          refuse_key(name, key, "unknown key of a sine");
        }
      }
      const char* missing = !amplitude   ? "amplitude_rad"
                            : !frequency ? "frequency_hz"
                            : !phase     ? "phase_rad"
                                         : nullptr;
      if (ok() && missing) refuse_key(name, missing, "is missing");
    }
    if (ok() && signal.sine_count == 0) refuse_key(name, "multisine", "must hold a sine");
  }

  // The segments' durations, read in microseconds, as whole control periods.
  void whole_periods(CalibrationPlan& plan) {
    for (int index = 0; index < plan.segment_count; ++index) {
      Segment& segment = plan.segments[std::size_t(index)];
      const std::uint32_t microseconds = segment.ticks;
      if (microseconds % plan.control_period_us != 0) {
        std::array<char, 40> key{};
        std::snprintf(key.data(), key.size(), "segments[%d].duration_s", index);
        refuse(key.data(), "must be a whole number of control periods");
        return;
      }
      segment.ticks = microseconds / plan.control_period_us;
    }
  }

  util::JsonReader reader_;
  PlanFileResult result_;
};

}  // namespace detail

// Parses a calibration plan's text into `plan`. On a problem `plan` is not to be used and the
// result names the key.
inline PlanFileResult parse_calibration_plan(std::string_view text, CalibrationPlan& plan) {
  return detail::PlanFileParser(text).parse(plan);
}

}  // namespace ep::calibration
