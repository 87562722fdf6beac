// Everything an episode is run with, apart from the design itself. Each field is declared, with
// its default, range, unit and description, exactly once: in the settings table of
// host/config/settings.cpp. The structs here only hold values; default_run_config() fills them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "shared/body/muscle_realization.h"
#include "shared/robot/robot_layout.h"

namespace ep {

using JointArray = std::array<double, robot::kActuatedJointCount>;  // (6) in actuated order

// Where the passive muscle forces come from: physical (the springs act at every physics step
// and bypass the motors) or emulated (the motors render the whole body network once per
// control period, within the actuator envelope). One choice for the host, the weights file
// and the firmware: shared/body/muscle_realization.h.
using body::MuscleRealization;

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

// Torque-speed envelope per joint (docs/design.md 7.2): available motoring torque falls
// linearly from peak at rest to zero at the no-load speed; braking may use the full peak.
struct ActuatorConfig {
  JointArray peak_torque_nm;
  JointArray rated_torque_nm;
  JointArray no_load_speed_rad_s;
};

struct RewardConfig {
  double alpha;          // energy penalty weight [1/W]: P_E = alpha * mean absolute power
  double beta1;          // weight of negative moment-arm magnitudes [1/m]
  double beta2;          // weight of negative stiffnesses [m/sqrt(N)]
  double gamma;          // L1 weight of positive moment-arm magnitudes [1/m]
  double torque_weight;  // thermal penalty weight [1/(N m)]; 0: off (the paper's reward)
  double pulley_ratio_weight;  // [1/m] per metre a magnitude falls short of max r / max ratio
  double max_pulley_ratio;     // largest over smallest pulley P_R allows (export: 30 mm / 1 mm)
  double success_distance_m;
};

enum class ControllerKind {
  // obs -> hidden -> f_a (20: muscles 0..9 of the left leg, then of the right) -> body -> tau.
  embodied,
  // obs -> [n1, n2] -> tau (6), no body network: the paper's baseline (Experiment C).
  conventional,
};

// The shape of the controller a training run builds.
struct ControllerConfig {
  ControllerKind kind;
  std::vector<int> hidden_sizes;  // tanh hidden layer widths, e.g. {1} or {16, 16}
};

// How the body's sign constraints r_i > 0, k_i > 0 are kept during training.
enum class ConstraintMode {
  soft,  // paper: any sign is searchable, negative values cost P_neg
  hard,  // r_i and k_i are exp() of the search coordinates: always positive, P_neg = 0
};

enum class CovarianceKind { full, diagonal };

// Whether training searches the body with the controller.
enum class BodyTraining { trained, fixed };

struct TrainConfig {
  int iterations;
  int population_size;  // 0: CMA-ES default 4 + floor(3 ln n)
  double initial_sigma;
  CovarianceKind covariance;
  int restarts;  // IPOP restarts; 0: plain CMA-ES
  // Generations without a new best design after which an IPOP restart starts (0: only when
  // CMA-ES converges).
  int stagnation_generations;
  ConstraintMode constraints;
  int episodes_per_candidate;
  // The fitness is the mean reward of this fraction of a candidate's episodes, its worst ones
  // (host/train/candidate_fitness.h); 1: the mean of all.
  double worst_fraction;
  int checkpoint_every;
  // Selection of the run's best design: each generation's best candidate is re-run on this many
  // fixed held-out initial-angle seeds at physics_step_s / validation_step_divisor; when it beats
  // the best so far there, on confirmation_episodes more, and the best design is the validated
  // one of the highest standing (host/train/validated_selection.h). 0 validation episodes: the
  // best training reward, which rewards candidates that exploit the coarse step or a lucky seed.
  int validation_episodes;
  int confirmation_episodes;
  int validation_step_divisor;
  // "default", "none" or a variations file (host/config/variations_file.h): the robots training
  // episodes run on. Read when a run starts; the run keeps the file's contents.
  std::string variations;
  // "none" or a design file whose search coordinates are CMA-ES's initial mean.
  std::string initial_design;
  BodyTraining body;  // fixed: initial_design's body, the controller alone searched
};

// Search coordinates x map to physical values by these scales (docs/design.md 6.4: the
// scaling that worked in a prototype). x0 is 1 for moment arms in soft mode and 0 otherwise.
struct SearchScaleConfig {
  double hidden_weight;          // hidden-layer weights and biases = scale * x
  double velocity_weight_factor;  // first-layer weights on velocities: hidden_weight * this * x
  double active_force_weight_n;  // f_a output weights [N] = scale * x
  double active_force_bias_n;    // f_a output biases [N] = scale * x
  double torque_weight_nm;       // conventional torque output weights [N m] = scale * x
  double torque_bias_nm;         // conventional torque output biases [N m] = scale * x
  double moment_arm_m;           // r [m] = scale * x (soft) or scale * exp(x) (hard)
  double stiffness;              // k [sqrt(N)/m] = scale * x (soft) or scale * exp(x) (hard)
  double bias_m;                 // b [m] = scale * x
};

struct RunConfig {
  EpisodeConfig episode;
  ObservationConfig observation;
  ActuatorConfig actuator;
  RewardConfig reward;
  ControllerConfig controller;
  TrainConfig train;
  SearchScaleConfig search;
};

// Designs are judged at a 5x finer physics step than they trained at (docs/design.md 7.1), so
// that a gait that only works through the training step's integration error does not pass.
inline constexpr double kJudgingStepDivisor = 5;

// `config` at its judging step: episode.physics_step_s / kJudgingStepDivisor.
inline RunConfig judging_step_config(const RunConfig& config) {
  RunConfig judging = config;
  judging.episode.physics_step_s /= kJudgingStepDivisor;
  return judging;
}

}  // namespace ep
