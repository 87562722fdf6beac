// The robot model: an MJCF loaded into MuJoCo and bound to what the code needs by name.
//
// Loading checks the contract stated at the top of models/wheel_leg.xml and names what is
// missing or wrong (a joint, a tendon, a site, a sign), so a bad model is an InputError at load
// time, never a crash or a silent -1 index later. One RobotModel is shared read-only by every
// episode runner (one mjData each).
#pragma once

#include <array>
#include <filesystem>

#include "host/config/run_config.h"
#include "host/sim/mujoco_handles.h"
#include "shared/body/leg_topology.h"

namespace ep {

struct JointBinding {
  int qpos_address;
  int dof_address;
  double range_min_rad;
  double range_max_rad;
};

using MuscleLengths = std::array<double, body::kMusclesPerLeg>;  // (10) [m], row order

// Where the robot is: free on the floor (walking), or on a calibration stand that clamps its
// torso in the world with the feet off the ground (ep calibration-plan, ep identify, the HIL's
// stand scenarios).
enum class Mount { floor, stand };

// How high the stand holds the torso above where the model draws it [m]: the legs hang free,
// fully stretched, with room to spare (they are 0.38 m long).
inline constexpr double kStandLiftM = 0.3;

class RobotModel {
 public:
  // Loads and binds the MJCF at `path`, at the physics step of `config`: the one place
  // MuJoCo's time step is set, so a model and the config it runs with cannot disagree. Throws
  // InputError naming the problem.
  // On the stand the torso's free joint is removed before compiling (the torso is welded to the
  // world, kStandLiftM higher); every other body, joint, geom and site is the model's.
  static RobotModel load(const std::filesystem::path& path, const RunConfig& config,
                         Mount mount = Mount::floor);

  RobotModel(RobotModel&&) = default;
  RobotModel& operator=(RobotModel&&) = default;
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  // The model as written: its muscle tendons for drawing and for the geometry checks at load.
  const mjModel& model() const { return *model_; }
  // The model episodes step: the same MJCF compiled without its <tendon> section when its
  // tendons carry no force (no stiffness, damping, friction loss or limit, nothing acting or
  // sensing through them), else a copy of model(). The muscles reach the joints as torques from
  // the body network, never through MuJoCo's tendons, so stepping without them computes the
  // same trajectory bit for bit without their kinematics (a quarter of mj_step's time on
  // models/wheel_leg.xml, build/ci/bin/episode_profile). Every body, joint, geom and site keeps
  // its id.
  const mjModel& physics_model() const { return *physics_model_; }
  // Whether physics_model() is the tendon-free compilation.
  bool physics_model_has_no_tendons() const { return physics_model_->ntendon == 0; }
  const std::filesystem::path& path() const { return path_; }

  // MuJoCo's time step [s]: the config's episode.physics_step_s it was loaded with.
  double physics_step_s() const { return model_->opt.timestep; }

  // The 6 actuated joints in actuated order (hip_l knee_l ankle_l hip_r knee_r ankle_r).
  const std::array<JointBinding, robot::kActuatedJointCount>& joints() const { return joints_; }
  int torso_body() const { return torso_body_; }
  // x y z, then quaternion w x y z; -1 on the stand (no free joint).
  int root_qpos_address() const { return root_qpos_address_; }
  Mount mount() const { return mount_; }
  bool on_stand() const { return mount_ == Mount::stand; }

  // l(0) [m]: each muscle's route length at the zero posture, per leg (0 left, 1 right).
  const MuscleLengths& route_length_at_zero_m(int leg) const { return route_length_m_[leg]; }
  // Tendon id of a muscle, for drawing and geometry.
  int muscle_tendon(int leg, int muscle) const { return muscle_tendons_[leg][muscle]; }

 private:
  RobotModel() = default;

  std::filesystem::path path_;
  Mount mount_ = Mount::floor;
  ModelHandle model_;
  ModelHandle physics_model_;
  std::array<JointBinding, robot::kActuatedJointCount> joints_{};
  int torso_body_ = -1;
  int root_qpos_address_ = -1;
  std::array<std::array<int, body::kMusclesPerLeg>, robot::kLegCount> muscle_tendons_{};
  std::array<MuscleLengths, robot::kLegCount> route_length_m_{};
};

// A model's joint limits must contain the initial-angle ranges; throws InputError naming the
// joint otherwise.
void check_initial_angle_ranges(const RobotModel& robot, const EpisodeConfig& episode);

}  // namespace ep
