#include "host/sim/episode_runner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/config/settings.h"
#include "host/control/observation.h"
#include "host/sim/design_command_source.h"
#include "host/sim/reward.h"
#include "shared/motor/mit_protocol.h"
#include "shared/body/two_legs.h"
#include "shared/motor/torque_speed_envelope.h"

namespace ep {
namespace {

constexpr double kLiftClearanceM = 1e-3;  // gap left under the lowest contact after reset

int divergence_warnings(const mjData& data) {
  return data.warning[mjWARN_BADQPOS].number + data.warning[mjWARN_BADQVEL].number +
         data.warning[mjWARN_BADQACC].number;
}

int all_warnings(const mjData& data) {
  int total = 0;
  for (int index = 0; index < mjNWARNING; ++index) total += data.warning[index].number;
  return total;
}

}  // namespace

EpisodeRunner::EpisodeRunner(const RobotModel& robot, const RunConfig& config)
    : robot_(robot), config_(config) {
  validate_run_config(config_);
  check_initial_angle_ranges(robot_, config_.episode);
  if (std::abs(robot_.physics_step_s() - config_.episode.physics_step_s) >
      1e-12 * config_.episode.physics_step_s) {
    // A programming error, not bad input: RobotModel::load takes the step from the config, so
    // only a model loaded for another config can get here.
    throw InputError("model '" + robot_.path().string() + "' was loaded for a physics step of " +
                     std::to_string(robot_.physics_step_s()) + " s but this runner's config asks for " +
                     std::to_string(config_.episode.physics_step_s) + " s");
  }
  substeps_ = int(std::lround(config_.episode.control_period_s / config_.episode.physics_step_s));
  model_ = &robot_.physics_model();
  data_.reset(mj_makeData(&robot_.physics_model()));
  observation_.resize(std::size_t(observation_size(config_.observation)));
}

void EpisodeRunner::reset(std::uint64_t seed) {
  const mjModel& model = *model_;
  mjData& data = *data_;
  mj_resetData(&model, &data);
  Random random(seed);
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    data.qpos[robot_.joints()[std::size_t(joint)].qpos_address] =
        random.uniform(config_.episode.initial_angle_min_rad[std::size_t(joint)],
                       config_.episode.initial_angle_max_rad[std::size_t(joint)]);
  }
  mj_forward(&model, &data);
  if (robot_.on_stand()) return;  // the feet hang above the floor
  // Bent legs can reach below the floor: lift the whole robot so it starts just above it.
  double deepest_m = 0.0;
  for (int contact = 0; contact < data.ncon; ++contact) {
    deepest_m = std::min(deepest_m, data.contact[contact].dist);
  }
  if (deepest_m < 0.0) {
    data.qpos[robot_.root_qpos_address() + 2] += -deepest_m + kLiftClearanceM;
    mj_forward(&model, &data);
  }
}

void EpisodeRunner::check_design(const Design& design) const {
  const bool embodied = design.kind == ControllerKind::embodied;
  if (design.controller.input_size() != int(observation_.size())) {
    throw InputError("controller takes " + std::to_string(design.controller.input_size()) +
                     " inputs but the observation has " + std::to_string(observation_.size()) +
                     " (observation.phase_clock_hz decides whether a clock is included)");
  }
  if (design.controller.output_size() != controller_output_size(design.kind)) {
    throw InputError("a " + std::string(controller_kind_name(design.kind)) +
                     " controller must have " +
                     std::to_string(controller_output_size(design.kind)) + " outputs, not " +
                     std::to_string(design.controller.output_size()));
  }
  if (embodied != design.body.has_value()) {
    throw InputError(embodied ? "an embodied design needs a body"
                              : "a conventional design has no body");
  }
}

EpisodeRunner::EpisodeSetup EpisodeRunner::set_up(const Design& design, const BuiltRobot* built) {
  EpisodeSetup setup;
  setup.springs = design.kind == ControllerKind::embodied &&
                  config_.episode.muscles == MuscleRealization::physical;
  for (std::size_t joint = 0; joint < setup.limits.size(); ++joint) {
    setup.limits[joint] = {config_.actuator.peak_torque_nm[joint],
                           config_.actuator.no_load_speed_rad_s[joint]};
  }
  model_ = &robot_.physics_model();
  if (!built) {
    if (setup.springs) setup.leg_bodies.fill(body::make_leg_body(*design.body));
    return setup;
  }
  if (setup.springs) setup.leg_bodies = built_leg_bodies(*design.body, *built);
  if (setup.springs) setup.linear_springs = built->linear_springs;
  setup.motor_torque_scale = built->motor_torque_scale;
  setup.latency_periods = built->latency_periods;
  setup.quantize_sensing = built->quantize_sensing;
  setup.velocity_noise_rad_s = built->velocity_noise_rad_s;
  sensing_noise_ = NormalRandom(built->noise_seed);
  command_history_ = {};
  // The runner's own copy of the model, fresh from the robot's each episode, then as built.
  varied_model_.reset(mj_copyModel(varied_model_.release(), &robot_.physics_model()));
  apply_to_model(*built, robot_, *varied_model_, *data_);
  model_ = varied_model_.get();
  return setup;
}

void EpisodeRunner::sense_for_controller(const EpisodeSetup& setup, JointState& joints) {
  if (setup.quantize_sensing) {
    // The drivers' encoding (their defaults: +-12.5 rad in 16 bits, +-50 rad/s in 12).
    const motor::ActuatorRanges ranges{};
    for (std::size_t joint = 0; joint < joints.angle_rad.size(); ++joint) {
      joints.angle_rad[joint] = motor::unpack_value(
          motor::pack_value(float(joints.angle_rad[joint]), ranges.position_rad, 16),
          ranges.position_rad, 16);
      joints.velocity_rad_s[joint] = motor::unpack_value(
          motor::pack_value(float(joints.velocity_rad_s[joint]), ranges.velocity_rad_s, 12),
          ranges.velocity_rad_s, 12);
    }
  }
  if (setup.velocity_noise_rad_s > 0.0) {
    for (double& velocity : joints.velocity_rad_s) {
      velocity += setup.velocity_noise_rad_s * sensing_noise_.next();
    }
  }
}

const JointArray& EpisodeRunner::delayed_command(const EpisodeSetup& setup, int step,
                                                 const JointArray& commanded_torque_nm) {
  if (setup.latency_periods == 0) return commanded_torque_nm;
  const std::size_t slots = command_history_.size();
  command_history_[std::size_t(step) % slots] = commanded_torque_nm;
  static const JointArray kNoCommand{};
  if (step < setup.latency_periods) return kNoCommand;  // nothing has arrived yet
  return command_history_[std::size_t(step - setup.latency_periods) % slots];
}

void EpisodeRunner::start_recording(EpisodeRecording& recording) const {
  const mjData& data = *data_;
  recording.initial_qpos.assign(data.qpos, data.qpos + model_->nq);
  recording.steps.clear();
  recording.steps.reserve(std::size_t(config_.episode.control_steps));
  recording.applied_torque_nm.clear();
  recording.applied_torque_nm.reserve(std::size_t(config_.episode.control_steps) *
                                      std::size_t(substeps_));
}

void EpisodeRunner::sense(JointState& joints) const {
  const mjData& data = *data_;
  const auto& bindings = robot_.joints();
  for (std::size_t joint = 0; joint < bindings.size(); ++joint) {
    joints.angle_rad[joint] = data.qpos[bindings[joint].qpos_address];
    joints.velocity_rad_s[joint] = data.qvel[bindings[joint].dof_address];
  }
}

void EpisodeRunner::act(const EpisodeSetup& setup, const JointState& joints,
                        const JointArray& commanded_torque_nm, EpisodeTotals& totals,
                        PhysicsStepTorques& torques) {
  torques.passive_nm = {};
  if (setup.springs && !setup.linear_springs) {
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      body::set_leg_joints(torques.passive_nm, leg,
                           body::passive_joint_torque_nm(setup.leg_bodies[std::size_t(leg)],
                                                         body::leg_joints(joints.angle_rad, leg)));
    }
  } else if (setup.springs) {
    // -R^T f(z) with each muscle's linear law f in place of ReLU2(K z).
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      const body::LegBody<double>& leg_body = setup.leg_bodies[std::size_t(leg)];
      const body::MuscleVector<double> extension =
          body::muscle_extension_m(leg_body, body::leg_joints(joints.angle_rad, leg));
      body::MuscleVector<double> force{};
      for (std::size_t row = 0; row < force.size(); ++row) {
        force[row] = -(*setup.linear_springs)[std::size_t(leg)][row].tension_n(extension[row]);
      }
      body::set_leg_joints(torques.passive_nm, leg,
                           body::joint_torque_from_muscle_force_nm(leg_body, force));
    }
  }
  mjData& data = *data_;
  const auto& bindings = robot_.joints();
  double joint_power_w = 0.0;
  double motor_power_w = 0.0;
  for (std::size_t joint = 0; joint < bindings.size(); ++joint) {
    const double velocity = joints.velocity_rad_s[joint];
    torques.motor_nm[joint] =
        setup.motor_torque_scale[joint] *
        motor::deliverable_torque_nm(setup.limits[joint], commanded_torque_nm[joint], velocity);
    torques.applied_nm[joint] = torques.motor_nm[joint] + torques.passive_nm[joint];
    data.qfrc_applied[bindings[joint].dof_address] = torques.applied_nm[joint];
    joint_power_w += std::abs(torques.applied_nm[joint] * velocity);
    motor_power_w += std::abs(torques.motor_nm[joint] * velocity);
    totals.motor_torque_squared_sum[joint] += torques.motor_nm[joint] * torques.motor_nm[joint];
  }
  const double physics_step_s = config_.episode.physics_step_s;
  totals.joint_energy_j += joint_power_w * physics_step_s;
  totals.motor_energy_j += motor_power_w * physics_step_s;
  totals.peak_motor_power_w = std::max(totals.peak_motor_power_w, motor_power_w);
}

void EpisodeRunner::record_step(int step, const JointState& joints,
                                const JointArray& commanded_torque_nm,
                                const body::RobotMuscleVector<double>& active_force_n,
                                const PhysicsStepTorques& torques, EpisodeRecording& recording) const {
  const mjData& data = *data_;
  const int torso = robot_.torso_body();
  StepRecord record{};
  record.step = step;
  record.time_s = data.time;
  record.angle_rad = joints.angle_rad;
  record.velocity_rad_s = joints.velocity_rad_s;
  record.commanded_torque_nm = commanded_torque_nm;
  record.motor_torque_nm = torques.motor_nm;
  record.passive_torque_nm = torques.passive_nm;
  record.active_force_n = active_force_n;
  std::copy_n(data.xpos + 3 * torso, 3, record.torso_position_m.begin());
  record.qpos.assign(data.qpos, data.qpos + model_->nq);
  recording.steps.push_back(record);
}

bool EpisodeRunner::fell(EpisodeResult& result) const {
  const mjData& data = *data_;
  const int torso = robot_.torso_body();
  const double torso_height_m = data.xpos[3 * torso + 2];
  const double torso_up_z = data.xmat[9 * torso + 8];  // world z of the torso's z axis
  const double tilt_rad = std::acos(std::clamp(torso_up_z, -1.0, 1.0));  // 0 upright, pi on its back
  if (torso_height_m < config_.episode.fall_torso_height_m ||
      tilt_rad > config_.episode.fall_tilt_rad) {
    result.fell = true;
  }
  return result.fell;
}

void EpisodeRunner::score(const Design& design, const EpisodeTotals& totals,
                          EpisodeResult& result) const {
  const mjData& data = *data_;
  const EpisodeConfig& episode = config_.episode;
  const double duration_s = double(totals.physics_steps) * episode.physics_step_s;
  result.distance_m = totals.last_x_m - totals.start_x_m;
  result.lateral_drift_m = totals.last_y_m - totals.start_y_m;
  result.mean_joint_power_w = duration_s > 0 ? totals.joint_energy_j / duration_s : 0.0;
  result.mean_motor_power_w = duration_s > 0 ? totals.motor_energy_j / duration_s : 0.0;
  result.peak_motor_power_w = totals.peak_motor_power_w;
  for (std::size_t joint = 0; joint < result.rms_motor_torque_nm.size(); ++joint) {
    result.rms_motor_torque_nm[joint] =
        totals.physics_steps > 0
            ? std::sqrt(totals.motor_torque_squared_sum[joint] / double(totals.physics_steps))
            : 0.0;
  }
  // Paper Eq. (12): alpha/T times the sum over control steps of the (period-mean) absolute
  // power; T is the configured length, so an early fall does not raise the average.
  result.energy_penalty = config_.reward.alpha * (totals.joint_energy_j / episode.control_period_s) /
                          double(episode.control_steps);
  if (design.kind == ControllerKind::embodied) {
    const BodyPenalties penalties = body_penalties(*design.body, config_.reward);
    result.negative_penalty = penalties.negative_penalty;
    result.l1_penalty = penalties.l1_penalty;
    result.pulley_ratio_penalty = penalties.pulley_ratio_penalty;
  }
  // Optional thermal term (not in the paper): RMS motor torque above the rated torque.
  for (std::size_t joint = 0; joint < result.rms_motor_torque_nm.size(); ++joint) {
    result.torque_penalty +=
        config_.reward.torque_weight *
        std::max(0.0, result.rms_motor_torque_nm[joint] - config_.actuator.rated_torque_nm[joint]);
  }
  result.reward =
      result.distance_m - (result.energy_penalty + result.negative_penalty + result.l1_penalty +
                           result.torque_penalty + result.pulley_ratio_penalty);
  result.success = !result.fell && result.distance_m > config_.reward.success_distance_m;
  result.simulation_warnings = all_warnings(data) - totals.warnings_at_start;
}

EpisodeResult EpisodeRunner::run(const Design& design, std::uint64_t seed,
                                 EpisodeRecording* recording, CommandSource* command_source,
                                 const BuiltRobot* built) {
  check_design(design);
  mjData& data = *data_;
  DesignCommandSource design_command(design, config_.episode.muscles);
  if (!command_source) command_source = &design_command;
  const EpisodeSetup setup = set_up(design, built);
  const mjModel& model = *model_;
  // On the stand the torso does not move: no distance, no fall.
  const int root = robot_.root_qpos_address();
  auto torso_x_m = [&] { return root < 0 ? 0.0 : data.qpos[root]; };
  auto torso_y_m = [&] { return root < 0 ? 0.0 : data.qpos[root + 1]; };

  reset(seed);
  EpisodeTotals totals;
  totals.warnings_at_start = all_warnings(data);
  const int divergence_at_start = divergence_warnings(data);
  if (recording) start_recording(*recording);
  totals.start_x_m = totals.last_x_m = torso_x_m();
  totals.start_y_m = totals.last_y_m = torso_y_m();

  EpisodeResult result;
  JointState joints;
  PhysicsStepTorques torques;
  for (int step = 0; step < config_.episode.control_steps; ++step) {
    if (command_source->finished()) break;
    // Sense and decide, once per control period.
    sense(joints);
    JointState sensed = joints;
    sense_for_controller(setup, sensed);
    build_observation(config_.observation, sensed.angle_rad, sensed.velocity_rad_s, data.time,
                      observation_);
    JointArray decided{};
    body::RobotMuscleVector<double> active_force{};  // f_a (20), embodied designs only
    command_source->command(observation_, decided, active_force);
    const JointArray commanded = delayed_command(setup, step, decided);

    // Act: hold the command over the period's physics steps.
    for (int substep = 0; substep < substeps_; ++substep) {
      if (substep > 0) sense(joints);
      act(setup, joints, commanded, totals, torques);
      if (recording) {
        recording->applied_torque_nm.push_back(torques.applied_nm);
        if (substep == 0) record_step(step, joints, commanded, active_force, torques, *recording);
      }
      mj_step(&model, &data);
      ++totals.physics_steps;
    }

    result.steps = step + 1;
    if (divergence_warnings(data) != divergence_at_start) {
      // MuJoCo has reset the state; the last good position is where the episode ended.
      result.diverged = true;
      result.fell = true;
      break;
    }
    totals.last_x_m = torso_x_m();
    totals.last_y_m = torso_y_m();
    if (root >= 0 && fell(result)) break;
  }
  score(design, totals, result);
  return result;
}

}  // namespace ep
