#include "host/export/muscle_spec.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "host/common/number_text.h"
#include "host/config/muscle_names.h"
#include "host/export/linear_spring_fit.h"

namespace ep {
namespace {

// Scaling makes the largest radius equal to the bound up to rounding; allow for that.
constexpr double kRadiusTolerance = 1e-9;

std::string millimetres(double metres) { return fixed_text(metres * 1e3, 2) + " mm"; }

double squared_stretch(double stiffness, double extension_m) {
  const double stretch = std::max(0.0, stiffness * extension_m);
  return stretch * stretch;
}

// One muscle as it is built: its spring, natural length, pulleys and worst case over the
// joint ranges (and over the walks, when `walking_extension_m` is given).
MuscleSpec muscle_spec(const body::BodyDesign<double>& scaled_body,
                       const body::LegBody<double>& leg_body, const RobotModel& robot, int leg,
                       int row, const double* walking_extension_m) {
  const std::size_t index = std::size_t(row);
  MuscleSpec muscle;
  muscle.name = muscle_name(std::size_t(leg), index);
  muscle.leg = leg;
  muscle.row = row;
  muscle.biarticular = body::spanned_joint_count(row) == 2;
  muscle.stiffness = scaled_body.stiffness[index];
  muscle.spring_coefficient_n_per_m2 = muscle.stiffness * muscle.stiffness;
  muscle.route_length_m = robot.route_length_at_zero_m(leg)[index];
  muscle.pre_extension_m = scaled_body.bias_m[index];
  muscle.natural_length_m = muscle.route_length_m - muscle.pre_extension_m;
  // z1 is linear in the angles, so its maximum over the box of joint ranges is at a corner:
  // each joint at whichever end lengthens the muscle.
  double max_extension_m = muscle.pre_extension_m;
  for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
    const double arm = leg_body.moment_arm_m[index][std::size_t(joint)];
    if (body::moment_arm_sign(row, joint) == 0) continue;
    const JointBinding& binding = robot.joints()[std::size_t(robot::actuated_joint_index(leg, joint))];
    max_extension_m += std::max(arm * binding.range_min_rad, arm * binding.range_max_rad);
    muscle.pulleys.push_back({joint, std::abs(arm), arm > 0.0});
  }
  if (walking_extension_m) {
    muscle.walking_max_extension_m = *walking_extension_m;
    muscle.walking_max_force_n = squared_stretch(muscle.stiffness, muscle.walking_max_extension_m);
    max_extension_m = std::max(max_extension_m, muscle.walking_max_extension_m);
  }
  muscle.max_extension_m = max_extension_m;
  muscle.max_force_n = squared_stretch(muscle.stiffness, max_extension_m);
  for (int point = 0; point < kForceTablePoints; ++point) {
    const double extension_m =
        std::max(0.0, max_extension_m) * double(point) / double(kForceTablePoints - 1);
    muscle.force_table.push_back({extension_m, squared_stretch(muscle.stiffness, extension_m)});
  }
  return muscle;
}

// Why `muscle` cannot be built within `limits`, each reason naming the muscle and the numbers,
// so the designer knows what to change.
void add_problems(const MuscleSpec& muscle, bool buildable, const SpringLimits& limits,
                  std::vector<std::string>& problems) {
  if (!buildable) problems.push_back(muscle.name + ": a negative moment arm or stiffness cannot be built");
  if (muscle.natural_length_m <= 0.0) {
    problems.push_back(muscle.name + ": natural length l_0 = l(0) - b' = " +
                       millimetres(muscle.route_length_m) + " - " +
                       millimetres(muscle.pre_extension_m) + " <= 0");
  }
  for (const PulleySpec& pulley : muscle.pulleys) {
    const std::string joint_name(robot::kLegJointNames[std::size_t(pulley.joint)]);
    if (pulley.radius_m > limits.max_pulley_radius_m * (1.0 + kRadiusTolerance)) {
      problems.push_back(muscle.name + ": " + joint_name + " pulley radius " +
                         millimetres(pulley.radius_m) + " above the largest allowed " +
                         millimetres(limits.max_pulley_radius_m));
    }
    if (pulley.radius_m < limits.min_pulley_radius_m) {
      problems.push_back(muscle.name + ": " + joint_name + " pulley radius " +
                         millimetres(pulley.radius_m) + " below the smallest allowed " +
                         millimetres(limits.min_pulley_radius_m));
    }
  }
  if (muscle.max_force_n > limits.max_force_n) {
    problems.push_back(muscle.name + ": spring force up to " + fixed_text(muscle.max_force_n, 1) +
                       " N over the joint ranges, above the limit of " +
                       fixed_text(limits.max_force_n, 1) + " N");
  }
  if (muscle.max_extension_m > limits.max_extension_m) {
    problems.push_back(muscle.name + ": spring extension up to " +
                       millimetres(muscle.max_extension_m) +
                       " over the joint ranges and walks, above the limit of " +
                       millimetres(limits.max_extension_m));
  }
}

}  // namespace

ManufacturingSpec manufacturing_spec(const body::BodyDesign<double>& scaled_body, double scale,
                                     const RobotModel& robot, const SpringLimits& limits,
                                     const ObservationSet* walks) {
  ManufacturingSpec spec;
  spec.scale = scale;
  spec.limits = limits;
  const body::LegBody<double> leg_body = body::make_leg_body(scaled_body);
  const bool walked = walks != nullptr && walks->rows() > 0;
  const LegExtensions walking = walked ? walking_extensions_m(leg_body, *walks) : LegExtensions{};
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (int row = 0; row < body::kMusclesPerLeg; ++row) {
      const std::vector<double>& samples = walking[std::size_t(leg)][std::size_t(row)];
      const double walking_max_m =
          walked ? *std::max_element(samples.begin(), samples.end()) : 0.0;
      MuscleSpec muscle =
          muscle_spec(scaled_body, leg_body, robot, leg, row, walked ? &walking_max_m : nullptr);
      if (walked) muscle.linear_fit = fit_linear_spring(muscle.stiffness, samples);
      add_problems(muscle, body::muscle_buildable(scaled_body, row), limits, spec.problems);
      spec.muscles.push_back(std::move(muscle));
    }
  }
  return spec;
}

}  // namespace ep
