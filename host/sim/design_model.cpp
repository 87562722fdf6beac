#include "host/sim/design_model.h"

#include "host/common/file_hash.h"

namespace ep {

RobotModel load_design_model(const DesignFile& file, const RunConfig& config, Mount mount) {
  RobotModel robot = RobotModel::load(file.model_path, config, mount);
  check_model_hash(file, sha256_file_hex(file.model_path));
  return robot;
}

}  // namespace ep
