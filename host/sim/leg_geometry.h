// One leg of the robot model in its sagittal plane at the zero posture, for drawings: the
// joint centres, the bone chain, and each muscle's route through its sites. Read from the
// model with mj_forward, so the drawing is the model, not a copy of its numbers.
#pragma once

#include <array>
#include <vector>

#include "host/sim/robot_model.h"

namespace ep {

struct SagittalPoint {
  double x_m;  // forward
  double z_m;  // up
};

struct LegGeometry {
  // hip, knee, ankle joint centres, then the foot's contact point.
  std::array<SagittalPoint, 4> chain{};
  // Per muscle (row order), its sites from origin to insertion.
  std::array<std::vector<SagittalPoint>, body::kMusclesPerLeg> muscle_route{};
};

// `leg`: 0 left, 1 right. Positions are relative to the hip joint centre.
LegGeometry leg_geometry(const RobotModel& robot, int leg);

}  // namespace ep
