#include "host/config/variations_file.h"

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "host/config/toml_config.h"

namespace ep {
namespace {

using nlohmann::json;

// One key of the file: where its value goes and the least and most it may be.
struct SpanKey {
  ValueSpan RobotVariations::*span;
  double least;
  double most;
  bool integer = false;
};

const std::map<std::string, std::map<std::string, SpanKey>>& span_keys() {
  static const std::map<std::string, std::map<std::string, SpanKey>> keys = {
      {"ground", {{"friction", {&RobotVariations::ground_friction, 0.0, 10.0}}}},
      {"mass",
       {{"link_scale", {&RobotVariations::link_mass_scale, 0.01, 100.0}},
        {"torso_payload_kg", {&RobotVariations::torso_payload_kg, 0.0, 100.0}}}},
      {"joints",
       {{"damping_scale", {&RobotVariations::joint_damping_scale, 0.0, 100.0}},
        {"coulomb_friction_nm", {&RobotVariations::joint_coulomb_friction_nm, 0.0, 100.0}},
        {"armature_scale", {&RobotVariations::rotor_armature_scale, 0.0, 100.0}}}},
      {"motors",
       {{"torque_scale", {&RobotVariations::motor_torque_scale, 0.0, 10.0}},
        {"latency_periods",
         {&RobotVariations::latency_periods, 0.0, double(kMaxLatencyPeriods), true}}}},
      {"sensing", {{"velocity_noise_rad_s", {&RobotVariations::velocity_noise_rad_s, 0.0, 100.0}}}},
      {"muscles",
       {{"spring_rate_percent", {&RobotVariations::spring_rate_percent, -99.0, 1000.0}},
        {"natural_length_mm", {&RobotVariations::natural_length_mm, -1000.0, 1000.0}},
        {"pulley_radius_mm", {&RobotVariations::pulley_radius_mm, -100.0, 100.0}}}},
  };
  return keys;
}

[[noreturn]] void refuse(std::string_view where, const std::string& why) {
  throw InputError("variations '" + std::string(where) + "': " + why);
}

std::string bounds(const SpanKey& key) {
  return "from " + std::to_string(key.least) + " to " + std::to_string(key.most);
}

ValueSpan read_span(const json& value, const SpanKey& key, std::string_view path,
                    const std::string& name) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    refuse(path, name + " must be a range [min, max] of two numbers");
  }
  const ValueSpan span{value[0].get<double>(), value[1].get<double>()};
  if (!(span.min <= span.max)) {
    refuse(path, name + " has min " + std::to_string(span.min) + " above max " +
                     std::to_string(span.max));
  }
  if (!(span.min >= key.least && span.max <= key.most)) {
    refuse(path, name + " must lie " + bounds(key) + " (given [" + std::to_string(span.min) + ", " +
                     std::to_string(span.max) + "])");
  }
  if (key.integer && (std::floor(span.min) != span.min || std::floor(span.max) != span.max)) {
    refuse(path, name + " counts whole control periods: its ends must be integers");
  }
  return span;
}

}  // namespace

RobotVariations read_variations_file(const std::filesystem::path& path) {
  return read_variations_document(read_toml_config(path), path.string());
}

RobotVariations read_variations_document(const json& document, std::string_view path) {
  RobotVariations variations;
  if (!document.is_object()) refuse(path, "must be a table of sections");
  if (document.value("format", "") != "ep-variations" || document.value("version", 0) != 1) {
    refuse(path, "must have format = \"ep-variations\" and version = 1");
  }
  for (const auto& [section, value] : document.items()) {
    if (section == "format" || section == "version") continue;
    const auto found = span_keys().find(section);
    if (found == span_keys().end() || !value.is_object()) {
      refuse(path, "unknown key '" + section +
                       "' (sections: ground, mass, joints, motors, sensing, muscles)");
    }
    for (const auto& [key, item] : value.items()) {
      const std::string name = section + "." + key;
      if (name == "sensing.quantize") {
        if (!item.is_boolean()) refuse(path, name + " must be true or false");
        variations.quantize_sensing = item.get<bool>();
        continue;
      }
      if (name == "muscles.max_pulley_radius_mm") {
        if (!item.is_number() || !(item.get<double>() > 0.0 && item.get<double>() <= 1000.0)) {
          refuse(path, name + " must be a radius above 0 and at most 1000 mm");
        }
        variations.max_pulley_radius_mm = item.get<double>();
        continue;
      }
      const auto span_key = found->second.find(key);
      if (span_key == found->second.end()) refuse(path, "unknown key '" + name + "'");
      variations.*(span_key->second.span) = read_span(item, span_key->second, path, name);
    }
  }
  return variations;
}

}  // namespace ep
