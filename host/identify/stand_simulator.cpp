#include "host/identify/stand_simulator.h"

#include <cmath>

#include "host/common/input_error.h"
#include "shared/body/two_legs.h"
#include "shared/motor/torque_speed_envelope.h"

namespace ep::identify {

StandSimulator::StandSimulator(const RobotModel& stand, const RunConfig& config,
                               const body::BodyDesign<double>& design_body)
    : stand_(stand), config_(config), design_body_(design_body) {
  if (!stand.on_stand()) throw InputError("the stand simulator needs the model on the stand");
  substeps_ = int(std::lround(config.episode.control_period_s / config.episode.physics_step_s));
  model_.reset(mj_copyModel(nullptr, &stand.physics_model()));
  data_.reset(mj_makeData(model_.get()));
  set_robot(nominal_robot(stand));
}

void StandSimulator::set_robot(const BuiltRobot& built) {
  model_.reset(mj_copyModel(model_.release(), &stand_.physics_model()));
  apply_to_model(built, stand_, *model_, *data_);
  legs_ = built_leg_bodies(design_body_, built);
  torque_scale_ = built.motor_torque_scale;
}

void StandSimulator::rollout(const JointArray& angle, const JointArray& velocity,
                             std::span<const JointArray> commands, std::span<JointArray> angles) {
  const mjModel& model = *model_;
  mjData& data = *data_;
  const auto& joints = stand_.joints();
  mj_resetData(&model, &data);
  for (std::size_t joint = 0; joint < joints.size(); ++joint) {
    data.qpos[joints[joint].qpos_address] = angle[joint];
    data.qvel[joints[joint].dof_address] = velocity[joint];
  }
  // As the episode runner's reset ends: the solver starts warm from this state's forward pass.
  mj_forward(&model, &data);
  JointArray now_angle{}, passive{};
  for (std::size_t period = 0; period < commands.size(); ++period) {
    for (int substep = 0; substep < substeps_; ++substep) {
      for (std::size_t joint = 0; joint < joints.size(); ++joint) {
        now_angle[joint] = data.qpos[joints[joint].qpos_address];
      }
      for (int leg = 0; leg < robot::kLegCount; ++leg) {
        body::set_leg_joints(passive, leg,
                             body::passive_joint_torque_nm(legs_[std::size_t(leg)],
                                                           body::leg_joints(now_angle, leg)));
      }
      for (std::size_t joint = 0; joint < joints.size(); ++joint) {
        const double joint_velocity = data.qvel[joints[joint].dof_address];
        const motor::TorqueSpeedLimits<double> limits{config_.actuator.peak_torque_nm[joint],
                                                      config_.actuator.no_load_speed_rad_s[joint]};
        const double motor_nm =
            torque_scale_[joint] *
            motor::deliverable_torque_nm(limits, commands[period][joint], joint_velocity);
        data.qfrc_applied[joints[joint].dof_address] = motor_nm + passive[joint];
      }
      mj_step(&model, &data);
    }
    for (std::size_t joint = 0; joint < joints.size(); ++joint) {
      angles[period][joint] = data.qpos[joints[joint].qpos_address];
    }
  }
}

}  // namespace ep::identify
