// Design files: a design plus the model and settings it belongs to, as JSON.
//
//   {
//     "format": "ep-design", "version": 1,
//     "name": "...",                       optional, free text
//     "description": "...",                optional, free text
//     "model": "../wheel_leg.xml",         MJCF path, relative to this file's folder
//     "config": { "episode": {...}, ... }, optional overrides of the settings' defaults
//     "controller": {
//       "kind": "embodied" | "conventional",
//       "layers": [ {"activation": "tanh" | "identity",
//                    "weights": [[...], ...],      (outputs x inputs)
//                    "bias": [...]}, ... ]         (outputs)
//     },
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

#include "host/config/run_config.h"
#include "host/design/design.h"

namespace ep {

inline constexpr int kDesignFormatVersion = 1;

struct DesignFile {
  std::filesystem::path path;
  std::string name;
  std::string description;
  std::filesystem::path model_path;  // resolved against the design file's folder
  RunConfig config;                  // defaults with the file's "config" applied
  Design design;
};

DesignFile load_design_file(const std::filesystem::path& path);

}  // namespace ep
