// The robot's actuated joints and legs: names and order every layer agrees on.
//
// Order of the 6 actuated joints everywhere (observations, torques, motor map, CAN ids):
//   0 hip_l  1 knee_l  2 ankle_l  3 hip_r  4 knee_r  5 ankle_r
// Angles in rad, zero = the model's drawn posture, extension positive, flexion negative.
#pragma once

#include <array>
#include <string_view>

namespace ep::robot {

inline constexpr int kLegCount = 2;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kActuatedJointCount = kLegCount * kJointsPerLeg;

inline constexpr std::array<std::string_view, kLegCount> kLegSuffixes = {"_l", "_r"};
inline constexpr std::array<std::string_view, kJointsPerLeg> kLegJointNames = {"hip", "knee",
                                                                               "ankle"};
inline constexpr std::array<std::string_view, kActuatedJointCount> kActuatedJointNames = {
    "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r"};

// Index of joint `joint_in_leg` (0 hip, 1 knee, 2 ankle) of leg `leg` (0 left, 1 right) in the
// actuated-joint order above.
constexpr int actuated_joint_index(int leg, int joint_in_leg) {
  return leg * kJointsPerLeg + joint_in_leg;
}

}  // namespace ep::robot
