#include "host/identify/plan_file.h"

#include <array>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "shared/calibration/calibration_plan_file.h"

namespace ep::identify {
namespace {

using nlohmann::json;

// A float as the shortest decimal that reads back to the same float (0.1f as 0.1, not as
// 0.10000000149011612), so that the file reads as it was meant.
double exact(float value) {
  std::array<char, 32> text{};
  const auto written = std::to_chars(text.data(), text.data() + text.size() - 1, value);
  *written.ptr = '\0';
  return std::strtod(text.data(), nullptr);
}

json six(const std::array<float, calibration::kJointCount>& values) {
  json list = json::array();
  for (const float value : values) list.push_back(exact(value));
  return list;
}

json signal_json(const calibration::JointSignal& signal) {
  if (signal.kind == calibration::SignalKind::chirp) {
    return {{"chirp",
             {{"amplitude_rad", exact(signal.amplitude_rad)},
              {"start_frequency_hz", exact(signal.start_frequency_hz)},
              {"end_frequency_hz", exact(signal.end_frequency_hz)}}}};
  }
  json sines = json::array();
  for (int index = 0; index < signal.sine_count; ++index) {
    const calibration::Sine& sine = signal.sines[std::size_t(index)];
    sines.push_back({{"amplitude_rad", exact(sine.amplitude_rad)},
                     {"frequency_hz", exact(sine.frequency_hz)},
                     {"phase_rad", exact(sine.phase_rad)}});
  }
  return {{"multisine", sines}};
}

}  // namespace

calibration::CalibrationPlan read_plan_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::error_code error_code;
  if (!stream || std::filesystem::is_directory(path, error_code)) {
    throw InputError("cannot read calibration plan '" + path.string() + "'");
  }
  std::string text;
  text.resize(calibration::kMaxPlanFileBytes + 1);
  stream.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(stream.gcount()));
  if (text.size() > calibration::kMaxPlanFileBytes) {
    throw InputError("calibration plan '" + path.string() + "' is larger than " +
                     std::to_string(calibration::kMaxPlanFileBytes) +
                     " bytes: not a calibration plan");
  }
  calibration::CalibrationPlan plan;
  const calibration::PlanFileResult result = calibration::parse_calibration_plan(text, plan);
  if (!result.ok) {
    throw InputError("calibration plan '" + path.string() + "': " + result.message.data());
  }
  return plan;
}

std::string plan_file_text(const calibration::CalibrationPlan& plan) {
  json segments = json::array();
  for (int index = 0; index < plan.segment_count; ++index) {
    const calibration::Segment& segment = plan.segments[std::size_t(index)];
    json joints = json::object();
    for (int joint = 0; joint < calibration::kJointCount; ++joint) {
      const calibration::JointSignal& signal = segment.joints[std::size_t(joint)];
      if (signal.kind == calibration::SignalKind::hold) continue;
      joints[std::string(robot::kActuatedJointNames[std::size_t(joint)])] = signal_json(signal);
    }
    segments.push_back(
        {{"name", std::string(segment.name.data())},
         {"use", segment.use == calibration::SegmentUse::check ? "check" : "fit"},
         {"duration_s", double(segment.ticks) * double(plan.control_period_us) / 1e6},
         {"joints", joints}});
  }
  const json document = {{"format", std::string(calibration::kPlanFormat)},
                         {"version", calibration::kPlanFileVersion},
                         {"control_period_us", plan.control_period_us},
                         {"ramp_s", exact(plan.ramp_s)},
                         {"centre_rad", six(plan.centre_rad)},
                         {"stiffness_nm_per_rad", six(plan.stiffness_nm_per_rad)},
                         {"damping_nm_s_per_rad", six(plan.damping_nm_s_per_rad)},
                         {"torque_limit_nm", six(plan.torque_limit_nm)},
                         {"duration_s", plan.duration_s()},
                         {"segments", segments}};
  return document.dump(2) + "\n";
}

}  // namespace ep::identify
