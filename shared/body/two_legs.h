// Splitting whole-robot vectors into the two legs the body network works on.
//
// Joint vectors (6) are in actuated order, left leg first (shared/robot/robot_layout.h); muscle
// vectors (20) hold the left leg's muscles 0..9, then the right leg's.
#pragma once

#include <algorithm>
#include <array>

#include "shared/body/body_network.h"

namespace ep::body {

inline constexpr int kMuscleCount = robot::kLegCount * kMusclesPerLeg;  // 20

template <typename Scalar>
using RobotJointVector = std::array<Scalar, robot::kActuatedJointCount>;  // (6)
template <typename Scalar>
using RobotMuscleVector = std::array<Scalar, kMuscleCount>;  // (20)

// The 3 joint values of leg `leg` (0 left, 1 right).
template <typename Scalar>
constexpr JointVector<Scalar> leg_joints(const RobotJointVector<Scalar>& joints, int leg) {
  JointVector<Scalar> values{};
  std::copy_n(joints.begin() + robot::actuated_joint_index(leg, 0), kJointsPerLeg, values.begin());
  return values;
}

// Writes the 3 joint values of leg `leg` into the robot's joint vector.
template <typename Scalar>
constexpr void set_leg_joints(RobotJointVector<Scalar>& joints, int leg,
                              const JointVector<Scalar>& values) {
  std::copy(values.begin(), values.end(), joints.begin() + robot::actuated_joint_index(leg, 0));
}

// The 10 muscle values of leg `leg`.
template <typename Scalar>
constexpr MuscleVector<Scalar> leg_muscles(const RobotMuscleVector<Scalar>& muscles, int leg) {
  MuscleVector<Scalar> values{};
  std::copy_n(muscles.begin() + leg * kMusclesPerLeg, kMusclesPerLeg, values.begin());
  return values;
}

}  // namespace ep::body
