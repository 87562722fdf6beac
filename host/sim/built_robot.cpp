#include "host/sim/built_robot.h"

#include <algorithm>
#include <cmath>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/config/muscle_names.h"
#include "host/design/pulley_scale.h"
#include "host/sim/episode_result_json.h"

namespace ep {
namespace {

double draw(Random& random, const ValueSpan& span) { return random.uniform(span.min, span.max); }

// One value per joint, each from its own range (`span_of(joint)`): one draw a joint, so the
// rest of the stream does not depend on which joints have their own ranges.
template <typename SpanOf>
JointArray draw_per_joint(Random& random, SpanOf span_of) {
  JointArray values{};
  for (std::size_t joint = 0; joint < values.size(); ++joint) {
    values[joint] = draw(random, span_of(joint));
  }
  return values;
}

// A whole number of periods from [min, max], each equally likely.
int draw_periods(Random& random, const ValueSpan& span) {
  const int low = int(span.min);
  const int count = int(span.max) - low + 1;
  return low + std::min(count - 1, int(random.uniform() * double(count)));
}

}  // namespace

std::uint64_t robot_seed(std::uint64_t episode_seed) {
  // One SplitMix64 step of the seed under a fixed key: unrelated to the posture's stream.
  Random mix(episode_seed ^ 0x5EEDB0D1E5ull);
  return mix.next_u64();
}

BuiltRobot nominal_robot(const RobotModel& robot) {
  BuiltRobot built;
  built.link_mass_scale.assign(std::size_t(robot.model().nbody), 1.0);
  return built;
}

BuiltRobot draw_robot(const RobotVariations& variations, const RobotModel& robot,
                      std::uint64_t seed) {
  // One stream, a fixed order: the robot depends on the seed alone.
  Random random(seed);
  BuiltRobot built = nominal_robot(robot);
  built.ground_friction = draw(random, variations.ground_friction);
  for (const auto& [name, span] : variations.link_mass_scale_of_body) {
    if (mj_name2id(&robot.model(), mjOBJ_BODY, name.c_str()) <= 0) {
      throw InputError("variations: mass.links names body '" + name + "', which model '" +
                       robot.path().string() + "' does not have");
    }
  }
  for (std::size_t body = 1; body < built.link_mass_scale.size(); ++body) {
    const char* name = mj_id2name(&robot.model(), mjOBJ_BODY, int(body));
    built.link_mass_scale[body] =
        draw(random, name ? variations.link_mass_scale_of(name) : variations.link_mass_scale);
  }
  built.torso_payload_kg = draw(random, variations.torso_payload_kg);
  built.joint_damping_scale = draw_per_joint(
      random, [&](std::size_t joint) { return variations.joint_damping_scale_of(joint); });
  built.joint_coulomb_friction_nm = draw_per_joint(
      random, [&](std::size_t joint) { return variations.joint_coulomb_friction_nm_of(joint); });
  built.rotor_armature_scale = draw_per_joint(
      random, [&](std::size_t joint) { return variations.rotor_armature_scale_of(joint); });
  built.motor_torque_scale = draw_per_joint(
      random, [&](std::size_t joint) { return variations.motor_torque_scale_of(joint); });
  built.latency_periods = draw_periods(random, variations.latency_periods);
  built.quantize_sensing = variations.quantize_sensing;
  built.velocity_noise_rad_s = draw(random, variations.velocity_noise_rad_s);
  built.noise_seed = random.next_u64();
  built.max_pulley_radius_mm = variations.max_pulley_radius_mm;
  // Muscles as measured take the place of the ranges' draws, but are drawn all the same (a
  // measured value with a spread takes the same draw within its own range), so that the rest of
  // the stream, and with it the rest of a robot, does not depend on whether they are given.
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t row = 0; row < body::kMusclesPerLeg; ++row) {
      const MeasuredMuscle* measured =
          variations.measured_muscles ? &(*variations.measured_muscles)[leg][row] : nullptr;
      auto about = [](double value, double spread) -> ValueSpan {
        return {value - spread, value + spread};
      };
      built.spring_rate_percent[leg][row] =
          draw(random,
               measured ? about(measured->spring_rate_percent, measured->spring_rate_spread_percent)
                        : variations.spring_rate_percent);
      built.natural_length_mm[leg][row] = draw(
          random, measured ? about(measured->natural_length_mm, measured->natural_length_spread_mm)
                           : variations.natural_length_mm);
      for (std::size_t joint = 0; joint < body::kJointsPerLeg; ++joint) {
        const double drawn = draw(random, variations.pulley_radius_mm);
        built.pulley_radius_mm[leg][row][joint] =
            measured ? measured->pulley_radius_mm[joint] : drawn;
      }
    }
  }
  return built;
}

void set_built_muscles(BuiltRobot& built, BuiltMuscleQuantity quantity, std::size_t row,
                       double value) {
  const std::size_t first = row == kAllMuscleRows ? 0 : row;
  const std::size_t end = row == kAllMuscleRows ? body::kMusclesPerLeg : row + 1;
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t muscle = first; muscle < end; ++muscle) {
      switch (quantity) {
        case BuiltMuscleQuantity::spring_rate_percent:
          built.spring_rate_percent[leg][muscle] = value;
          break;
        case BuiltMuscleQuantity::natural_length_mm:
          built.natural_length_mm[leg][muscle] = value;
          break;
        case BuiltMuscleQuantity::pulley_radius_mm:
          built.pulley_radius_mm[leg][muscle].fill(value);
          break;
      }
    }
  }
}

LegBodies built_leg_bodies(const body::BodyDesign<double>& design_body, const BuiltRobot& built) {
  const double scale = pulley_scale_for_radius(design_body, 1e-3 * built.max_pulley_radius_mm);
  LegBodies legs{};
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    body::LegBody<double>& body = legs[std::size_t(leg)];
    body = body::make_leg_body(design_body);
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      const std::size_t row = std::size_t(muscle);
      for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
        double& arm = body.moment_arm_m[row][std::size_t(joint)];
        if (arm == 0.0) continue;  // no pulley at this joint
        const double change_m =
            1e-3 * built.pulley_radius_mm[std::size_t(leg)][row][std::size_t(joint)];
        arm += (arm > 0.0 ? change_m : -change_m) / scale;
      }
      body.stiffness[row] *=
          std::sqrt(1.0 + 0.01 * built.spring_rate_percent[std::size_t(leg)][row]);
      body.bias_m[row] -= 1e-3 * built.natural_length_mm[std::size_t(leg)][row] / scale;
    }
  }
  return legs;
}

void apply_to_model(const BuiltRobot& built, const RobotModel& robot, mjModel& model,
                    mjData& data) {
  const mjModel& original = robot.physics_model();
  for (int geom = 0; geom < model.ngeom; ++geom) {
    // A contact takes the larger friction of its two geoms: every geom gets the ground's.
    model.geom_friction[3 * geom] = built.ground_friction;
  }
  bool constants_changed = false;
  const int torso = robot.torso_body();
  const int feet[robot::kLegCount] = {mj_name2id(&model, mjOBJ_BODY, "foot_l"),
                                      mj_name2id(&model, mjOBJ_BODY, "foot_r")};
  for (int body = 1; body < model.nbody; ++body) {
    const double mass_kg = original.body_mass[body];
    double built_mass_kg = mass_kg * built.link_mass_scale[std::size_t(body)];
    if (body == torso) built_mass_kg += built.torso_payload_kg;
    if (body == feet[0] || body == feet[1]) built_mass_kg += built.foot_load_kg;
    // The inertia follows the mass: the part is heavier throughout, a payload sits at its centre.
    const double inertia_scale = mass_kg > 0.0 ? built_mass_kg / mass_kg : 1.0;
    model.body_mass[body] = built_mass_kg;
    for (int axis = 0; axis < 3; ++axis) {
      model.body_inertia[3 * body + axis] = original.body_inertia[3 * body + axis] * inertia_scale;
    }
    constants_changed |= built_mass_kg != mass_kg;
  }
  for (std::size_t joint = 0; joint < robot.joints().size(); ++joint) {
    const int dof = robot.joints()[joint].dof_address;
    model.dof_damping[dof] = original.dof_damping[dof] * built.joint_damping_scale[joint];
    model.dof_frictionloss[dof] =
        original.dof_frictionloss[dof] + built.joint_coulomb_friction_nm[joint];
    model.dof_armature[dof] = original.dof_armature[dof] * built.rotor_armature_scale[joint];
    constants_changed |= model.dof_armature[dof] != original.dof_armature[dof];
  }
  // Derived constants (subtree masses, the dofs' inverse weights) follow masses and armature.
  if (constants_changed) mj_setConst(&model, &data);
}

RobotVariations exact_variations(const BuiltRobot& built, const RobotModel& robot) {
  auto at = [](double value) { return ValueSpan{value, value}; };
  RobotVariations variations;
  variations.ground_friction = at(built.ground_friction);
  variations.torso_payload_kg = at(built.torso_payload_kg);
  for (int body = 1; body < robot.model().nbody; ++body) {
    const char* name = mj_id2name(&robot.model(), mjOBJ_BODY, body);
    if (name) {
      variations.link_mass_scale_of_body[name] = at(built.link_mass_scale[std::size_t(body)]);
    }
  }
  for (std::size_t joint = 0; joint < std::size_t(robot::kActuatedJointCount); ++joint) {
    JointRanges& ranges = variations.joint_ranges[joint];
    ranges.damping_scale = at(built.joint_damping_scale[joint]);
    ranges.coulomb_friction_nm = at(built.joint_coulomb_friction_nm[joint]);
    ranges.armature_scale = at(built.rotor_armature_scale[joint]);
    ranges.torque_scale = at(built.motor_torque_scale[joint]);
  }
  variations.latency_periods = at(double(built.latency_periods));
  variations.quantize_sensing = built.quantize_sensing;
  variations.velocity_noise_rad_s = at(built.velocity_noise_rad_s);
  variations.max_pulley_radius_mm = built.max_pulley_radius_mm;
  MeasuredMuscles muscles{};
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t row = 0; row < std::size_t(body::kMusclesPerLeg); ++row) {
      muscles[leg][row] = {built.spring_rate_percent[leg][row], built.natural_length_mm[leg][row],
                           built.pulley_radius_mm[leg][row], 0.0, 0.0};
    }
  }
  variations.measured_muscles = muscles;
  return variations;
}

nlohmann::json built_robot_json(const BuiltRobot& built, const RobotModel& robot) {
  nlohmann::json links = nlohmann::json::object();
  for (int body = 1; body < robot.model().nbody; ++body) {
    const char* name = mj_id2name(&robot.model(), mjOBJ_BODY, body);
    links[name ? name : "body" + std::to_string(body)] = built.link_mass_scale[std::size_t(body)];
  }
  nlohmann::json joints = nlohmann::json::object();
  nlohmann::json motors = {{"latency_periods", built.latency_periods}};
  for (std::size_t joint = 0; joint < std::size_t(robot::kActuatedJointCount); ++joint) {
    const std::string name(robot::kActuatedJointNames[joint]);
    joints[name] = {{"damping_scale", built.joint_damping_scale[joint]},
                    {"coulomb_friction_nm", built.joint_coulomb_friction_nm[joint]},
                    {"armature_scale", built.rotor_armature_scale[joint]}};
    motors[name] = {{"torque_scale", built.motor_torque_scale[joint]}};
  }
  nlohmann::json measured = nlohmann::json::array();
  for (std::size_t leg = 0; leg < std::size_t(robot::kLegCount); ++leg) {
    for (std::size_t muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      const auto& radius_mm = built.pulley_radius_mm[leg][muscle];
      measured.push_back({{"muscle", muscle_name(leg, muscle)},
                          {"spring_rate_percent", built.spring_rate_percent[leg][muscle]},
                          {"natural_length_mm", built.natural_length_mm[leg][muscle]},
                          {"pulley_radius_mm", {radius_mm[0], radius_mm[1], radius_mm[2]}}});
    }
  }
  return {{"ground", {{"friction", built.ground_friction}}},
          {"mass", {{"links", links}, {"torso_payload_kg", built.torso_payload_kg}}},
          {"joints", joints},
          {"motors", motors},
          {"sensing",
           {{"quantize", built.quantize_sensing},
            {"velocity_noise_rad_s", built.velocity_noise_rad_s}}},
          {"muscles", {{"measured", measured}}}};
}

}  // namespace ep
