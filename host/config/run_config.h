// Everything an episode is run with, apart from the design itself. Each field is declared, with
// its default, range, unit and description, exactly once: in the settings table of
// host/config/settings.cpp. The structs here only hold values; default_run_config() fills them.
#pragma once

#include <array>

#include "shared/robot/robot_layout.h"

namespace ep {

using JointArray = std::array<double, robot::kActuatedJointCount>;  // (6) in actuated order

// Where the passive muscle forces come from (DESIGN.md section 5 modes).
enum class MuscleRealization {
  // Built springs and pulleys: passive torque follows the joint angle at every physics step and
  // bypasses the motors; the motors render only the active part R^T f_a.
  physical,
  // No springs: the motors render the whole body network, computed once per control period
  // from the observed angles and limited by the actuator envelope.
  emulated,
};

struct EpisodeConfig {
  double control_period_s;
  double physics_step_s;
  int control_steps;
  JointArray initial_angle_min_rad;
  JointArray initial_angle_max_rad;
  double fall_torso_height_m;
  double fall_tilt_rad;
  MuscleRealization muscles;
};

struct ObservationConfig {
  double phase_clock_hz;  // 0: no clock input
};

// Torque-speed envelope per joint (DESIGN.md section 3a): available motoring torque falls
// linearly from peak at rest to zero at the no-load speed; braking may use the full peak.
struct ActuatorConfig {
  JointArray peak_torque_nm;
  JointArray rated_torque_nm;
  JointArray no_load_speed_rad_s;
};

struct RewardConfig {
  double alpha;  // energy penalty weight [1/W]: P_E = alpha * mean absolute power
  double beta1;  // weight of negative moment-arm magnitudes [1/m]
  double beta2;  // weight of negative stiffnesses [m/sqrt(N)]
  double gamma;  // L1 weight of positive moment-arm magnitudes [1/m]
  double success_distance_m;
};

struct RunConfig {
  EpisodeConfig episode;
  ObservationConfig observation;
  ActuatorConfig actuator;
  RewardConfig reward;
};

}  // namespace ep
