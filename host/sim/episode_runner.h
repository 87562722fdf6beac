// One episode of the co-design problem (docs/design.md 6.1): a design walks for T control
// steps from seeded initial joint angles, and every reward term comes back separately.
//
// Data flow per control step (period = substeps physics steps):
//   qpos, qvel of the 6 leg joints (+ phase clock) -> observation -> controller
//   embodied:     f_a (20) -> per leg R^T f_a (physical muscles) or the whole body network
//                 R^T(-ReLU2(K(R theta + b)) + f_a) (emulated muscles) -> commanded torque (6)
//   conventional: controller output -> commanded torque (6)
// and per physics step:
//   commanded torque -> torque-speed envelope at the current velocity -> motor torque
//   physical muscles: + passive torque -R^T ReLU2(K(R theta + b)) at the current angles
//   -> mjData.qfrc_applied of the leg dofs -> mj_step
// After each control step the torso is checked for a fall (height, tilt) and the simulation
// for divergence; either ends the episode early.
//
// Bit-reproducible: the same model, config, design and seed give the same result, in any
// thread. One runner owns one mjData; runners on different threads may share the RobotModel.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "host/config/run_config.h"
#include "host/common/normal_random.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/sim/built_robot.h"
#include "host/sim/command_source.h"
#include "host/sim/mujoco_handles.h"
#include "host/sim/robot_model.h"
#include "shared/body/two_legs.h"
#include "shared/motor/torque_speed_envelope.h"

namespace ep {

struct EpisodeResult {
  double distance_m = 0;             // q_T: forward (x) displacement of the torso [m]
  double lateral_drift_m = 0;        // sideways (y) displacement of the torso [m]
  double reward = 0;                 // q_T - (P_E + P_neg + P_L1 + P_T + P_R)
  double energy_penalty = 0;         // P_E
  double negative_penalty = 0;       // P_neg (0 for conventional designs)
  double l1_penalty = 0;             // P_L1 (0 for conventional designs)
  double torque_penalty = 0;         // P_T = reward.torque_weight * sum_i max(0, RMS_i - rated_i)
  double pulley_ratio_penalty = 0;   // P_R: pulleys too small to build (0 for conventional)
  int steps = 0;                     // control steps run (< T when it fell)
  bool fell = false;                 // torso too low or too tilted, or the simulation diverged
  bool diverged = false;             // MuJoCo reported a bad qpos/qvel/qacc
  bool success = false;              // not fallen and q_T > reward.success_distance_m
  double mean_joint_power_w = 0;     // mean over time of sum_i |tau_i v_i|, all joint torques
  double mean_motor_power_w = 0;     // the same for the motor torques alone
  double peak_motor_power_w = 0;     // largest sum_i |tau_motor,i v_i| of any physics step
  JointArray rms_motor_torque_nm{};  // per joint, to compare with actuator.rated_torque_nm
  int simulation_warnings = 0;       // MuJoCo warnings raised (contact/constraint overflow, ...)
};

// One control step as it happened.
struct StepRecord {
  int step;
  double time_s;
  JointArray angle_rad;
  JointArray velocity_rad_s;
  JointArray commanded_torque_nm;  // what the controller (or emulated body) asked the motors for
  JointArray motor_torque_nm;      // delivered at the first physics step of the period
  JointArray passive_torque_nm;    // built springs at that step (physical muscles), else 0
  body::RobotMuscleVector<double> active_force_n;  // f_a (embodied), else 0
  std::array<double, 3> torso_position_m;          // world x y z
  std::vector<double> qpos;                        // (nq) all positions at time_s, to redraw it

  // Exact equality of every field: recordings of the same episode are bit-identical.
  bool operator==(const StepRecord&) const = default;
};

struct EpisodeRecording {
  std::vector<double> initial_qpos;           // (nq) state the episode started from
  std::vector<StepRecord> steps;              // one per control step run
  std::vector<JointArray> applied_torque_nm;  // one per physics step: all leg torques applied
};

class EpisodeRunner {
 public:
  // Validates the config against the model (throws InputError) and allocates the mjData.
  EpisodeRunner(const RobotModel& robot, const RunConfig& config);

  // Runs one episode. Throws InputError if the design does not fit the config (observation or
  // output size, body present for embodied designs only). `recording`, when given, is filled.
  // `command_source`, when given, decides the motor commands instead of the design's
  // controller; the design's body still sets the built springs (physical muscles). `built`,
  // when given, is the robot the episode runs on (host/sim/built_robot.h); else the model's.
  EpisodeResult run(const Design& design, std::uint64_t seed,
                    EpisodeRecording* recording = nullptr,
                    CommandSource* command_source = nullptr, const BuiltRobot* built = nullptr);

  const RunConfig& config() const { return config_; }
  int physics_steps_per_control_step() const { return substeps_; }

 private:
  // What an episode of one design on one robot keeps fixed: its springs, the motors'
  // envelope, and how the robot was built.
  struct EpisodeSetup {
    bool springs = false;                // embodied design, physical muscles
    LegBodies leg_bodies{};              // the springs of each leg, as built
    std::optional<LegLinearSprings> linear_springs;  // bought in place of the quadratic ones
    std::array<motor::TorqueSpeedLimits<double>, robot::kActuatedJointCount> limits{};
    JointArray motor_torque_scale{1, 1, 1, 1, 1, 1};  // delivered per commanded torque
    int latency_periods = 0;             // a command acts this many periods after it was made
    bool quantize_sensing = false;       // the controller senses through the MIT encoding
    double velocity_noise_rad_s = 0.0;   // standard deviation on each velocity it senses
  };
  // The leg joints as the controller senses them.
  struct JointState {
    JointArray angle_rad{};
    JointArray velocity_rad_s{};
  };
  // One physics step's torques [N m] per joint.
  struct PhysicsStepTorques {
    JointArray motor_nm{};    // what the motors deliver: the command within the envelope
    JointArray passive_nm{};  // the built springs (physical muscles), else 0
    JointArray applied_nm{};  // their sum, into qfrc_applied
  };
  // What the episode sums up as it goes, for the result.
  struct EpisodeTotals {
    double joint_energy_j = 0;  // integral of sum_i |tau_i v_i| dt, all joint torques
    double motor_energy_j = 0;  // the same for the motor torques alone
    double peak_motor_power_w = 0;
    JointArray motor_torque_squared_sum{};  // [N^2 m^2], over physics steps
    long physics_steps = 0;
    double start_x_m = 0, start_y_m = 0;  // torso at the start [m, world]
    double last_x_m = 0, last_y_m = 0;    // and at the end of the last good control step
    int warnings_at_start = 0;
  };

  // The stages of run(), in order. Each is where a robot variation hooks in: reset (the
  // initial state), sense (what the drivers report), act (what the motors deliver).
  // design -> InputError unless it fits the config (observation, outputs, body).
  void check_design(const Design& design) const;
  // design, config, built robot -> the springs of each leg, each motor's envelope, the
  // robot's motors and sensing; the model the episode runs on (the runner's copy for a built
  // robot).
  EpisodeSetup set_up(const Design& design, const BuiltRobot* built);
  // The joints as the controller senses them: exact, or through the drivers' encoding and noise.
  void sense_for_controller(const EpisodeSetup& setup, JointState& joints);
  // The command that acts in this period: made `latency_periods` periods ago (zero before any).
  const JointArray& delayed_command(const EpisodeSetup& setup, int step,
                                    const JointArray& commanded_torque_nm);
  // seed -> mjData: reset, seeded initial joint angles, lifted to just above the floor.
  void reset(std::uint64_t seed);
  // mjData (the reset state) -> recording: initial qpos, room for every step.
  void start_recording(EpisodeRecording& recording) const;
  // mjData.qpos, qvel of the 6 leg joints -> joints.
  void sense(JointState& joints) const;
  // commanded torque, joints -> envelope -> motor torque (+ springs) -> mjData.qfrc_applied;
  // the step's power into totals.
  void act(const EpisodeSetup& setup, const JointState& joints,
           const JointArray& commanded_torque_nm, EpisodeTotals& totals,
           PhysicsStepTorques& torques);
  // The control step as it started (first physics step of the period) -> recording.
  void record_step(int step, const JointState& joints, const JointArray& commanded_torque_nm,
                   const body::RobotMuscleVector<double>& active_force_n,
                   const PhysicsStepTorques& torques, EpisodeRecording& recording) const;
  // mjData torso height and tilt -> result.fell; true when it fell.
  bool fell(EpisodeResult& result) const;
  // totals, design -> distance, power, RMS torques, every reward term.
  void score(const Design& design, const EpisodeTotals& totals, EpisodeResult& result) const;

  const RobotModel& robot_;
  RunConfig config_;
  const mjModel* model_ = nullptr;  // the episode's: robot_'s, or varied_model_
  ModelHandle varied_model_;        // a copy of robot_'s model for built robots
  DataHandle data_;
  // The last commands, by step modulo their count, for latency; and the sensing noise.
  std::array<JointArray, kMaxLatencyPeriods + 1> command_history_{};
  NormalRandom sensing_noise_{0};
  int substeps_ = 1;
  std::vector<double> observation_;
};

}  // namespace ep
