// Design files: a design plus the model and settings it belongs to, as JSON.
//
//   {
//     "format": "ep-design", "version": 1,
//     "name": "...",                       optional, free text
//     "description": "...",                optional, free text
//     "model": "../wheel_leg.xml",         MJCF path, relative to this file's folder
//     "model_sha256": "...",               optional: SHA-256 of the model file trained on;
//                                          loading refuses a model with another hash
//     "config": { "episode": {...}, ... }, optional overrides of the settings' defaults
//     "controller": {
//       "kind": "embodied" | "conventional",
//       "layers": [ {"activation": "tanh" | "identity",
//                    "weights": [[...], ...],      (outputs x inputs)
//                    "bias": [...]}, ... ]         (outputs)
//     },
//     "training": {...},                   optional: how the design was made (seed, generation,
//                                          fitness, ...); informational
//     "body": {                            embodied designs only
//       "moment_arm_m": [14 values],       r_0..r_13 [m]
//       "stiffness": [10 values],          k [sqrt(N)/m]
//       "bias_m": [10 values]              b [m]
//     }
//   }
//
// Reading is strict: unknown keys, wrong sizes or types are InputErrors that name the file and
// the JSON path of the problem.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/design/design.h"

namespace ep {

inline constexpr int kDesignFormatVersion = 1;

struct DesignFile {
  std::filesystem::path path;
  std::string name;
  std::string description;
  std::filesystem::path model_path;  // resolved against the design file's folder
  std::string model_sha256;          // lower-case hex, or empty when the file names none
  RunConfig config;                  // defaults with the file's "config" applied
  Design design;
  nlohmann::json training;  // null when absent
};

DesignFile load_design_file(const std::filesystem::path& path);

// The same checks on a design file's JSON already read (a copy kept inside a training run's
// checkpoint); `path` names it in errors, and its folder is where the model reference starts.
DesignFile read_design_document(const nlohmann::json& document, const std::filesystem::path& path);

// Throws InputError if the design names a model hash and `actual_sha256` differs.
void check_model_hash(const DesignFile& file, std::string_view actual_sha256);

// The JSON of a design file for `design` and `config`; the model is named by `model_reference`
// as written (relative to where the file will live) and its hash.
nlohmann::json design_file_json(const Design& design, const RunConfig& config,
                                const std::string& model_reference, const std::string& model_sha256,
                                const std::string& name, const std::string& description,
                                const nlohmann::json& training);

// Writes a design file atomically, naming the model relative to the file's folder.
void write_design_file(const std::filesystem::path& path, const Design& design,
                       const RunConfig& config, const std::filesystem::path& model_path,
                       const std::string& model_sha256, const std::string& name,
                       const std::string& description, const nlohmann::json& training);

}  // namespace ep
