// The declaration of every configurable value (docs/design.md 10, rule 9): key, type, default,
// range, unit, description. Config files, command-line flags, --help and the docs all come from
// this table.
//
// Keys are dotted paths ("episode.control_period_s"); in a JSON config they are nested objects
// ({"episode": {"control_period_s": 0.005}}). Per-joint settings take one number for all six
// joints or an array of six in actuated-joint order.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "host/config/run_config.h"

namespace ep {

enum class SettingType { real, integer, per_joint_real, choice, integer_list, text };

struct SettingInfo {
  std::string_view key;
  SettingType type;
  std::string_view unit;  // "" when dimensionless
  std::string_view description;
  std::string default_text;  // the default, as it would be written in a config
  std::string range_text;    // "[min, max]" or the allowed choices
};

// Every setting, in declaration order.
std::span<const SettingInfo> setting_infos();

// All settings at their defaults.
RunConfig default_run_config();

// Sets one setting from a JSON value; throws InputError naming the key and what was wrong
// (unknown key, wrong type, out of range).
void apply_setting(RunConfig& config, std::string_view key, const nlohmann::json& value);

// Sets one setting from command-line text: a number, "[a, b, ...]" or a choice name.
void apply_setting_text(RunConfig& config, std::string_view key, std::string_view text);

// Applies a (nested) JSON object of settings; `where` names its origin for error messages.
void apply_config_json(RunConfig& config, const nlohmann::json& object, std::string_view where);

// Checks relations between settings (the control period is a whole number of physics steps,
// initial-angle ranges are ordered); throws InputError.
void validate_run_config(const RunConfig& config);

// Every setting as a nested JSON object, the same shape apply_config_json reads.
nlohmann::json run_config_to_json(const RunConfig& config);

}  // namespace ep
