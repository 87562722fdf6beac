// Random body designs, postures and active forces for property tests, drawn from a caller-owned
// seeded generator. Ranges cover what training produces (paper Eq. 21: r up to 0.125 m, k from
// about 90 to 7200) with margin, and include slack and stretched muscles.
#pragma once

#include <random>

#include "shared/body/body_network.h"

namespace ep::body::test {

inline BodyDesign<double> random_body_design(std::mt19937_64& generator) {
  std::uniform_real_distribution<double> moment_arm_m(0.002, 0.15);
  std::uniform_real_distribution<double> log_stiffness(std::log(50.0), std::log(8000.0));
  std::uniform_real_distribution<double> bias_m(-0.03, 0.03);
  BodyDesign<double> design{};
  for (double& value : design.moment_arm_m) value = moment_arm_m(generator);
  for (double& value : design.stiffness) value = std::exp(log_stiffness(generator));
  for (double& value : design.bias_m) value = bias_m(generator);
  return design;
}

inline JointVector<double> random_joint_angles(std::mt19937_64& generator) {
  std::uniform_real_distribution<double> angle_rad(-1.2, 1.2);
  return {angle_rad(generator), angle_rad(generator), angle_rad(generator)};
}

inline MuscleVector<double> random_active_force(std::mt19937_64& generator) {
  std::uniform_real_distribution<double> force_n(-300.0, 300.0);
  MuscleVector<double> force{};
  for (double& value : force) value = force_n(generator);
  return force;
}

// Log-uniform scale a in [0.05, 20], never within 5% of 1 so a wrong transform shows.
inline double random_transform_scale(std::mt19937_64& generator) {
  std::uniform_real_distribution<double> log_scale(std::log(0.05), std::log(20.0));
  for (;;) {
    const double scale = std::exp(log_scale(generator));
    if (std::abs(scale - 1.0) > 0.05) return scale;
  }
}

}  // namespace ep::body::test
