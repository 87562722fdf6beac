#include "host/sim/design_model.h"

#include "host/common/file_hash.h"

namespace ep {

RobotModel load_design_model(const DesignFile& file, double physics_step_s) {
  RobotModel robot = RobotModel::load(file.model_path);
  check_model_hash(file, sha256_file_hex(file.model_path));
  robot.set_physics_step_s(physics_step_s);
  return robot;
}

}  // namespace ep
