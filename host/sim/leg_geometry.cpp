#include "host/sim/leg_geometry.h"

#include <string>

#include "host/common/input_error.h"
#include "host/sim/mujoco_handles.h"

namespace ep {

LegGeometry leg_geometry(const RobotModel& robot, int leg) {
  const mjModel& model = robot.model();
  DataHandle data(mj_makeData(&model));
  mj_forward(&model, data.get());
  const double* hip = nullptr;
  LegGeometry geometry;
  for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
    const std::string name(
        robot::kActuatedJointNames[std::size_t(leg * body::kJointsPerLeg + joint)]);
    const int id = mj_name2id(&model, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw InputError("model has no joint '" + name + "'");
    const double* anchor = data->xanchor + 3 * id;
    if (joint == 0) hip = anchor;
    geometry.chain[std::size_t(joint)] = {anchor[0] - hip[0], anchor[2] - hip[2]};
  }
  const std::string foot = std::string("foot") + std::string(robot::kLegSuffixes[std::size_t(leg)]);
  const int foot_geom = mj_name2id(&model, mjOBJ_GEOM, foot.c_str());
  if (foot_geom < 0) throw InputError("model has no geom '" + foot + "'");
  const double* contact = data->geom_xpos + 3 * foot_geom;
  geometry.chain[3] = {contact[0] - hip[0], contact[2] - hip[2] - model.geom_size[3 * foot_geom]};
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    const int tendon = robot.muscle_tendon(leg, muscle);
    const int first = model.tendon_adr[tendon];
    for (int wrap = first; wrap < first + model.tendon_num[tendon]; ++wrap) {
      if (model.wrap_type[wrap] != mjWRAP_SITE) continue;
      const double* site = data->site_xpos + 3 * model.wrap_objid[wrap];
      geometry.muscle_route[std::size_t(muscle)].push_back({site[0] - hip[0], site[2] - hip[2]});
    }
  }
  return geometry;
}

}  // namespace ep
