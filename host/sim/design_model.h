// The robot model a design file names, checked against the hash the design was trained on, at
// the physics step of the config it will be run with.
#pragma once

#include "host/design/design_file.h"
#include "host/sim/robot_model.h"

namespace ep {

// Throws InputError when the model cannot be loaded or its SHA-256 differs from the design's.
RobotModel load_design_model(const DesignFile& file, const RunConfig& config,
                             Mount mount = Mount::floor);

}  // namespace ep
