// Owning handles for MuJoCo's C objects (docs/design.md 10, rule 8) and the process-wide MuJoCo
// setup.
#pragma once

#include <memory>

#include <mujoco/mujoco.h>

namespace ep {

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using ModelHandle = std::unique_ptr<mjModel, ModelDeleter>;
using DataHandle = std::unique_ptr<mjData, DataDeleter>;

// Routes MuJoCo's messages away from MUJOCO_LOG.TXT in the working directory: warnings are
// dropped (episodes read mjData's warning counters and report them), errors go to stderr and
// end the process, as MuJoCo's default would. Idempotent and thread-safe.
void install_mujoco_message_handlers();

}  // namespace ep
