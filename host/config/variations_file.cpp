#include "host/config/variations_file.h"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>
#include <string>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "host/config/muscle_names.h"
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

double measured_number(const json& entry, const char* key, std::string_view path,
                       const std::string& muscle) {
  if (!entry.contains(key) || !entry.at(key).is_number() ||
      !std::isfinite(entry.at(key).get<double>())) {
    refuse(path, "muscles.measured: " + muscle + " needs a number " + key);
  }
  return entry.at(key).get<double>();
}

// A measured quantity given as a number, or as a range [min, max] about its value: the value
// (the range's middle) and its spread (half its width).
std::pair<double, double> measured_value(const json& entry, const char* key,
                                         std::string_view path, const std::string& muscle) {
  if (entry.contains(key) && entry.at(key).is_array()) {
    const json& range = entry.at(key);
    if (range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
        !std::isfinite(range[0].get<double>()) || !std::isfinite(range[1].get<double>()) ||
        !(range[0].get<double>() <= range[1].get<double>())) {
      refuse(path, "muscles.measured: " + muscle + " " + key +
                       " must be a number or a range [min, max] with min <= max");
    }
    const double low = range[0].get<double>(), high = range[1].get<double>();
    return {0.5 * (low + high), 0.5 * (high - low)};
  }
  return {measured_number(entry, key, path, muscle), 0.0};
}

// A joint's own table ([joints.hip_l], [motors.hip_l]): the keys of its section only.
void read_joint_ranges(const json& table, const std::map<std::string, SpanKey>& keys,
                       JointRanges& ranges, std::string_view path, const std::string& name) {
  for (const auto& [key, item] : table.items()) {
    const std::string full = name + "." + key;
    if (keys.find(key) == keys.end() || key == "latency_periods") {
      refuse(path, "unknown key '" + full + "'");
    }
    const ValueSpan span = read_span(item, keys.at(key), path, full);
    if (key == "damping_scale") ranges.damping_scale = span;
    if (key == "coulomb_friction_nm") ranges.coulomb_friction_nm = span;
    if (key == "armature_scale") ranges.armature_scale = span;
    if (key == "torque_scale") ranges.torque_scale = span;
  }
}

int joint_index(std::string_view name) {
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    if (robot::kActuatedJointNames[std::size_t(joint)] == name) return joint;
  }
  return -1;
}

// All 20 muscles, each once, by name.
MeasuredMuscles read_measured(const json& value, std::string_view path) {
  if (!value.is_array()) refuse(path, "muscles.measured must be an array of muscles");
  MeasuredMuscles muscles{};
  std::array<std::array<bool, body::kMusclesPerLeg>, robot::kLegCount> seen{};
  for (const json& entry : value) {
    if (!entry.is_object() || !entry.contains("muscle") || !entry.at("muscle").is_string()) {
      refuse(path, "muscles.measured: each entry needs muscle = \"<name>\"");
    }
    const std::string name = entry.at("muscle").get<std::string>();
    bool found = false;
    for (std::size_t leg = 0; leg < robot::kLegCount && !found; ++leg) {
      for (std::size_t row = 0; row < body::kMusclesPerLeg && !found; ++row) {
        if (muscle_name(leg, row) != name) continue;
        found = true;
        if (seen[leg][row]) refuse(path, "muscles.measured: " + name + " is given twice");
        seen[leg][row] = true;
        for (const auto& [key, item] : entry.items()) {
          if (key != "muscle" && key != "spring_rate_percent" && key != "natural_length_mm" &&
              key != "pulley_radius_mm") {
            refuse(path, "muscles.measured: unknown key '" + key + "' of " + name);
          }
        }
        MeasuredMuscle& muscle = muscles[leg][row];
        std::tie(muscle.spring_rate_percent, muscle.spring_rate_spread_percent) =
            measured_value(entry, "spring_rate_percent", path, name);
        if (!(muscle.spring_rate_percent - muscle.spring_rate_spread_percent > -100.0)) {
          refuse(path, "muscles.measured: " + name + " spring_rate_percent must be above -100");
        }
        std::tie(muscle.natural_length_mm, muscle.natural_length_spread_mm) =
            measured_value(entry, "natural_length_mm", path, name);
        const json radii = entry.value("pulley_radius_mm", json());
        if (!radii.is_array() || radii.size() != body::kJointsPerLeg) {
          refuse(path, "muscles.measured: " + name +
                           " needs pulley_radius_mm = [hip, knee, ankle] in mm off the spec");
        }
        for (std::size_t joint = 0; joint < body::kJointsPerLeg; ++joint) {
          if (!radii[joint].is_number()) {
            refuse(path, "muscles.measured: " + name + " pulley_radius_mm must be numbers");
          }
          muscle.pulley_radius_mm[joint] = radii[joint].get<double>();
        }
      }
    }
    if (!found) refuse(path, "muscles.measured: unknown muscle '" + name + "'");
  }
  for (std::size_t leg = 0; leg < robot::kLegCount; ++leg) {
    for (std::size_t row = 0; row < body::kMusclesPerLeg; ++row) {
      if (!seen[leg][row]) {
        refuse(path, "muscles.measured: " + muscle_name(leg, row) + " is missing");
      }
    }
  }
  return muscles;
}

}  // namespace

RobotVariations read_variations_file(const std::filesystem::path& path) {
  return read_variations_document(read_toml_config(path, "variations file"), path.string());
}

RobotVariations read_variations_document(const json& document, std::string_view path) {
  RobotVariations variations;
  if (!document.is_object()) refuse(path, "must be a table of sections");
  if (document.value("format", "") != "ep-variations" || document.value("version", 0) != 1) {
    refuse(path, "must have format = \"ep-variations\" and version = 1");
  }
  // A file of the header alone says nothing of the robot: it would read as the model itself,
  // silently (a file cut short, or the wrong file). models/variations/nominal.toml states that
  // robot explicitly, every range at its nominal value.
  if (document.size() <= 2) {
    refuse(path, "names no quantity (only format and version): a robot drawn from it would be "
                 "the model itself; say so with every range at its nominal value, as "
                 "models/variations/nominal.toml does, or leave --variations out");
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
      if (name == "muscles.measured") {
        variations.measured_muscles = read_measured(item, path);
        continue;
      }
      if ((section == "joints" || section == "motors") && joint_index(key) >= 0) {
        if (!item.is_object()) refuse(path, name + " must be a table of that joint's ranges");
        read_joint_ranges(item, found->second,
                          variations.joint_ranges[std::size_t(joint_index(key))], path, name);
        continue;
      }
      if (name == "mass.links") {
        if (!item.is_object()) refuse(path, name + " must be a table of body = [min, max]");
        for (const auto& [body, span] : item.items()) {
          variations.link_mass_scale_of_body[body] =
              read_span(span, found->second.at("link_scale"), path, name + "." + body);
        }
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
  if (variations.measured_muscles &&
      !(variations.spring_rate_percent.fixed() && variations.spring_rate_percent.min == 0.0 &&
        variations.natural_length_mm.fixed() && variations.natural_length_mm.min == 0.0 &&
        variations.pulley_radius_mm.fixed() && variations.pulley_radius_mm.min == 0.0)) {
    refuse(path, "muscles.measured gives the muscles as built: drop the muscles' ranges "
                 "(spring_rate_percent, natural_length_mm, pulley_radius_mm)");
  }
  return variations;
}

std::string variations_toml(const RobotVariations& variations) {
  std::ostringstream out;
  out.precision(17);
  auto write_measured = [&](const MeasuredMuscles& measured) {
    out << "measured = [\n";
    for (std::size_t leg = 0; leg < robot::kLegCount; ++leg) {
      for (std::size_t row = 0; row < body::kMusclesPerLeg; ++row) {
        const MeasuredMuscle& muscle = measured[leg][row];
        // A number, or the range about it when the value is uncertain.
        auto value = [&](double center, double spread) {
          std::ostringstream text;
          text.precision(17);
          if (spread > 0.0) {
            text << "[" << center - spread << ", " << center + spread << "]";
          } else {
            text << center;
          }
          return text.str();
        };
        out << "  {muscle = \"" << muscle_name(leg, row) << "\", spring_rate_percent = "
            << value(muscle.spring_rate_percent, muscle.spring_rate_spread_percent)
            << ", natural_length_mm = "
            << value(muscle.natural_length_mm, muscle.natural_length_spread_mm)
            << ", pulley_radius_mm = ["
            << muscle.pulley_radius_mm[0] << ", " << muscle.pulley_radius_mm[1] << ", "
            << muscle.pulley_radius_mm[2] << "]},\n";
      }
    }
    out << "]\n";
  };
  out << "format = \"ep-variations\"\nversion = 1\n";
  // The ranges from the table the reader reads them by; the few keys that are not ranges by
  // their section.
  for (const auto& [section, keys] : span_keys()) {
    out << "\n[" << section << "]\n";
    if (section == "sensing") {
      out << "quantize = " << (variations.quantize_sensing ? "true" : "false") << "\n";
    }
    if (section == "muscles") {
      out << "max_pulley_radius_mm = " << variations.max_pulley_radius_mm << "\n";
      if (variations.measured_muscles) {  // the muscles as built, in place of their ranges
        write_measured(*variations.measured_muscles);
        continue;
      }
    }
    for (const auto& [key, span_key] : keys) {
      const ValueSpan& value = variations.*span_key.span;
      out << key << " = [" << value.min << ", " << value.max << "]\n";
    }
  }
  // The joints', motors' and links' own ranges, as sub-tables after the sections.
  auto write_span = [&](const char* key, const std::optional<ValueSpan>& span) {
    if (span) out << key << " = [" << span->min << ", " << span->max << "]\n";
  };
  for (std::size_t joint = 0; joint < variations.joint_ranges.size(); ++joint) {
    const JointRanges& ranges = variations.joint_ranges[joint];
    const std::string name(robot::kActuatedJointNames[joint]);
    if (ranges.damping_scale || ranges.coulomb_friction_nm || ranges.armature_scale) {
      out << "\n[joints." << name << "]\n";
      write_span("armature_scale", ranges.armature_scale);
      write_span("coulomb_friction_nm", ranges.coulomb_friction_nm);
      write_span("damping_scale", ranges.damping_scale);
    }
    if (ranges.torque_scale) {
      out << "\n[motors." << name << "]\n";
      write_span("torque_scale", ranges.torque_scale);
    }
  }
  if (!variations.link_mass_scale_of_body.empty()) {
    out << "\n[mass.links]\n";
    for (const auto& [body, span] : variations.link_mass_scale_of_body) {
      out << body << " = [" << span.min << ", " << span.max << "]\n";
    }
  }
  return out.str();
}

}  // namespace ep
