// Config files in TOML: the same nested settings as a design file's "config" object,
//
//   [episode]
//   control_steps = 5000
//   [controller]
//   kind = "embodied"
//   hidden = [1]
//
// read into JSON so that one code path (apply_config_json) checks keys, types and ranges.
#pragma once

#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace ep {

// Parses the TOML file; throws InputError naming it as `what` ("config file", "variations
// file") when it is missing, and with its line and column for a syntax error.
nlohmann::json read_toml_config(const std::filesystem::path& path, std::string_view what);

}  // namespace ep
