// One robot as it may come out of the workshop: every quantity of a variations file
// (host/config/variations_file.h) drawn for one episode, and how it changes the simulation.
// The episode runner applies it (host/sim/episode_runner.h): the model's friction, masses,
// damping, dry friction and armature on its own copy of the model; the motors' torque and
// latency and the sensing where the runner commands and senses; the built muscles on the
// physical springs (emulated muscles are software: nothing of them is built).
//
// Deterministic: the same variations and seed give the same robot on any thread or rank (the
// draws use host/common/random.h in a fixed order). A robot drawn from ranges that are all
// fixed at the nominal values changes nothing, to the bit.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/config/pulley_limits.h"
#include "host/config/variations_file.h"
#include "host/sim/linear_spring.h"
#include "host/sim/robot_model.h"
#include "shared/body/body_network.h"
#include "shared/robot/robot_layout.h"

namespace ep {

using LegBodies = std::array<body::LegBody<double>, robot::kLegCount>;

struct BuiltRobot {
  double ground_friction = 1.0;
  std::vector<double> link_mass_scale;  // per model body (the world's unused) [x]
  double torso_payload_kg = 0.0;
  // A known mass hung at each foot's centre on the calibration stand [kg]: the absolute
  // reference of an identification (ep identify --loaded). 0 on a robot that walks.
  double foot_load_kg = 0.0;
  JointArray joint_damping_scale{1, 1, 1, 1, 1, 1};
  JointArray joint_coulomb_friction_nm{};
  JointArray rotor_armature_scale{1, 1, 1, 1, 1, 1};
  JointArray motor_torque_scale{1, 1, 1, 1, 1, 1};
  int latency_periods = 0;
  bool quantize_sensing = false;
  double velocity_noise_rad_s = 0.0;
  std::uint64_t noise_seed = 0;
  // The built muscles, per leg and muscle row, in built units: the spring's rate [% off the
  // spec], its natural length [mm off the spec] and each of its pulleys' radius [mm off].
  double max_pulley_radius_mm = 1e3 * kDefaultMaxPulleyRadiusM;
  std::array<body::MuscleVector<double>, robot::kLegCount> spring_rate_percent{};
  std::array<body::MuscleVector<double>, robot::kLegCount> natural_length_mm{};
  std::array<body::MomentArmMatrix<double>, robot::kLegCount> pulley_radius_mm{};
  // Linear springs bought in place of the quadratic ones (ep eval --muscle-law linear-fit), in
  // the units of the design the episode runs; empty: the design's quadratic springs.
  std::optional<LegLinearSprings> linear_springs;
};

// The seed of an episode's robot: its own stream, apart from the episode's initial posture,
// so an episode seed names both (the same robot for every candidate judged on that episode).
std::uint64_t robot_seed(std::uint64_t episode_seed);

// A robot drawn from `variations` with `seed` (link masses for `robot`'s bodies).
BuiltRobot draw_robot(const RobotVariations& variations, const RobotModel& robot,
                      std::uint64_t seed);

// The robot as modelled: what a variations file of fixed nominal ranges draws.
BuiltRobot nominal_robot(const RobotModel& robot);

// The legs' springs as built: the design's body with the built tolerances mapped back through
// the pulley scale a (a = max_pulley_radius / the body's largest pulley): R_ij off by
// sign(R_ij) dr_ij / a, b_i by -dl_i / a (a longer spring is less stretched), k_i by
// sqrt(1 + rate_i) (kappa = k^2). R entries that are zero stay zero.
LegBodies built_leg_bodies(const body::BodyDesign<double>& design_body, const BuiltRobot& built);

// A built muscle's quantities, in the built units of BuiltRobot's fields.
enum class BuiltMuscleQuantity { spring_rate_percent, natural_length_mm, pulley_radius_mm };

// Sets `quantity` of muscle `row` on both legs to `value` (every pulley of the muscle, for the
// radius); row kAllMuscleRows sets it on every muscle.
inline constexpr std::size_t kAllMuscleRows = body::kMusclesPerLeg;
void set_built_muscles(BuiltRobot& built, BuiltMuscleQuantity quantity, std::size_t row,
                       double value);

// `built`'s physical quantities on `model` (a copy of `robot`'s physics model), from `robot`'s own
// values: every contact's friction, masses and inertias (the torso's payload and the feet's
// loads included), the leg joints' damping, dry friction and armature; then mj_setConst when a
// mass or an armature changed. `data` is scratch for it.
void apply_to_model(const BuiltRobot& built, const RobotModel& robot, mjModel& model, mjData& data);

// A variations file whose every robot is `built`: each range a single value, per joint, per
// link and per muscle (variations_toml writes it).
RobotVariations exact_variations(const BuiltRobot& built, const RobotModel& robot);

// The drawn values, for a report: a variations document in the file's sections and names
// (docs/output-keys.md), each range a single value.
nlohmann::json built_robot_json(const BuiltRobot& built, const RobotModel& robot);

}  // namespace ep
