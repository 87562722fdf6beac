// The musculoskeletal body of one leg as a network layer (docs/design.md section 5):
//
//   z1  = R theta + b                 muscle extension from natural length [m]      (Eq. 8)
//   z2  = -ReLU2(K z1) + f_a          muscle force [N]; a slack muscle has none     (Eq. 9)
//   tau = R^T z2                      joint torques [N m]                           (Eq. 10-11)
//
// Reference kernels in the TFLite-Micro manner: plain structs in, values out, no heap, no I/O.
// Templated on the scalar so host (double), tests (float) and firmware share one definition.
// Both legs share one body design.
#pragma once

#include <array>

#include "shared/body/leg_topology.h"

namespace ep::body {

template <typename Scalar>
using JointVector = std::array<Scalar, kJointsPerLeg>;  // (3): hip, knee, ankle
template <typename Scalar>
using MuscleVector = std::array<Scalar, kMusclesPerLeg>;  // (10): muscles in row order
template <typename Scalar>
using MomentArmMatrix = std::array<JointVector<Scalar>, kMusclesPerLeg>;  // (10 x 3) [m]
template <typename Scalar>
using JointMatrix = std::array<JointVector<Scalar>, kJointsPerLeg>;  // (3 x 3)

// The trainable body: what CMA-ES optimizes and what the exporter turns into hardware.
template <typename Scalar>
struct BodyDesign {
  // r_0..r_13 [m]: pulley radii. Physically positive; a trained value may go negative, which the
  // reward penalizes (P_neg).
  std::array<Scalar, kMomentArmCount> moment_arm_m;
  // k [sqrt(N)/m]: passive force of muscle i is (k_i * extension_i)^2 when stretched.
  MuscleVector<Scalar> stiffness;
  // b [m]: extension at the zero posture, b = l(0) - l_0 (l_0: natural length).
  MuscleVector<Scalar> bias_m;
};

// ReLU2(x) = max(0, x)^2. The force of a one-sided quadratic spring; zero when slack.
template <typename Scalar>
constexpr Scalar relu2(Scalar x) {
  return x > Scalar(0) ? x * x : Scalar(0);
}

// R (10 x 3) [m] from the 14 magnitudes and the fixed sign pattern.
template <typename Scalar>
constexpr MomentArmMatrix<Scalar> moment_arm_matrix(
    const std::array<Scalar, kMomentArmCount>& moment_arm_m) {
  MomentArmMatrix<Scalar> matrix{};
  for (const MomentArmEntry& entry : kMomentArmPattern) {
    const Scalar magnitude = moment_arm_m[entry.magnitude];
    matrix[entry.muscle][entry.joint] = entry.sign > 0 ? magnitude : -magnitude;
  }
  return matrix;
}

// One leg's body, prepared once from a design (R expanded) and evaluated every step.
template <typename Scalar>
struct LegBody {
  MomentArmMatrix<Scalar> moment_arm_m;  // R (10 x 3) [m]
  MuscleVector<Scalar> stiffness;        // k [sqrt(N)/m]
  MuscleVector<Scalar> bias_m;           // b [m]
};

template <typename Scalar>
constexpr LegBody<Scalar> make_leg_body(const BodyDesign<Scalar>& design) {
  return {moment_arm_matrix(design.moment_arm_m), design.stiffness, design.bias_m};
}

// z1 = R theta + b [m]: each muscle's extension from its natural length.
template <typename Scalar>
constexpr MuscleVector<Scalar> muscle_extension_m(const LegBody<Scalar>& body,
                                                  const JointVector<Scalar>& joint_angle_rad) {
  MuscleVector<Scalar> extension{};
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    Scalar sum = body.bias_m[muscle];
    for (int joint = 0; joint < kJointsPerLeg; ++joint) {
      sum += body.moment_arm_m[muscle][joint] * joint_angle_rad[joint];
    }
    extension[muscle] = sum;
  }
  return extension;
}

// ReLU2(K z1) [N]: the passive (spring) tension of each muscle, >= 0.
template <typename Scalar>
constexpr MuscleVector<Scalar> passive_tension_n(const LegBody<Scalar>& body,
                                                 const MuscleVector<Scalar>& extension_m) {
  MuscleVector<Scalar> tension{};
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    tension[muscle] = relu2(body.stiffness[muscle] * extension_m[muscle]);
  }
  return tension;
}

// R^T f [N m] for a muscle force vector f [N].
template <typename Scalar>
constexpr JointVector<Scalar> joint_torque_from_muscle_force_nm(
    const LegBody<Scalar>& body, const MuscleVector<Scalar>& muscle_force_n) {
  JointVector<Scalar> torque{};
  for (int joint = 0; joint < kJointsPerLeg; ++joint) {
    Scalar sum = Scalar(0);
    for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
      sum += body.moment_arm_m[muscle][joint] * muscle_force_n[muscle];
    }
    torque[joint] = sum;
  }
  return torque;
}

// -R^T ReLU2(K(R theta + b)) [N m]: the torque of the springs alone (f_a = 0).
template <typename Scalar>
constexpr JointVector<Scalar> passive_joint_torque_nm(const LegBody<Scalar>& body,
                                                      const JointVector<Scalar>& joint_angle_rad) {
  MuscleVector<Scalar> force = passive_tension_n(body, muscle_extension_m(body, joint_angle_rad));
  for (Scalar& value : force) value = -value;
  return joint_torque_from_muscle_force_nm(body, force);
}

// tau = R^T(-ReLU2(K(R theta + b)) + f_a) [N m]: the whole forward pass.
template <typename Scalar>
constexpr JointVector<Scalar> joint_torque_nm(const LegBody<Scalar>& body,
                                              const JointVector<Scalar>& joint_angle_rad,
                                              const MuscleVector<Scalar>& active_force_n) {
  const MuscleVector<Scalar> tension =
      passive_tension_n(body, muscle_extension_m(body, joint_angle_rad));
  MuscleVector<Scalar> force{};
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    force[muscle] = active_force_n[muscle] - tension[muscle];
  }
  return joint_torque_from_muscle_force_nm(body, force);
}

// d tau / d theta (3 x 3) [N m / rad] at fixed f_a: -R^T diag(2 k_i ReLU(k_i z1_i)) R.
// The chain rule through ReLU2(u) (derivative 2 ReLU(u)) and u = K z1 (derivative K R) gives one
// factor of K inside the diagonal; the matrix is symmetric and negative semi-definite, so the
// springs never destabilize a joint on their own.
template <typename Scalar>
constexpr JointMatrix<Scalar> joint_torque_jacobian(const LegBody<Scalar>& body,
                                                    const JointVector<Scalar>& joint_angle_rad) {
  const MuscleVector<Scalar> extension = muscle_extension_m(body, joint_angle_rad);
  MuscleVector<Scalar> slope{};  // d tension / d extension [N/m]
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    const Scalar stretch = body.stiffness[muscle] * extension[muscle];
    slope[muscle] = stretch > Scalar(0) ? Scalar(2) * body.stiffness[muscle] * stretch : Scalar(0);
  }
  JointMatrix<Scalar> jacobian{};
  for (int row = 0; row < kJointsPerLeg; ++row) {
    for (int column = 0; column < kJointsPerLeg; ++column) {
      Scalar sum = Scalar(0);
      for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
        sum += body.moment_arm_m[muscle][row] * slope[muscle] * body.moment_arm_m[muscle][column];
      }
      jacobian[row][column] = -sum;
    }
  }
  return jacobian;
}

// Whether muscle `muscle` (row) can be built: its stiffness and every moment arm it spans are
// positive. Soft constraints (the paper's penalties) can leave trained values below zero.
template <typename Scalar>
constexpr bool muscle_buildable(const BodyDesign<Scalar>& design, int muscle) {
  if (!(design.stiffness[std::size_t(muscle)] > Scalar(0))) return false;
  for (const MomentArmEntry& entry : kMomentArmPattern) {
    if (entry.muscle == muscle &&
        !(design.moment_arm_m[std::size_t(entry.magnitude)] > Scalar(0))) {
      return false;
    }
  }
  return true;
}

}  // namespace ep::body
