// Muscle topology of one leg: which joints each of the 10 muscles spans, and with which sign.
//
// The moment-arm matrix R (10 muscles x 3 joints) has the fixed sign pattern of the paper's
// Eq. (16); its 14 non-zero entries are sign * r_k with magnitudes r_0..r_13:
//
//   row 0: [ r0,   0,    0  ]  mono, hip        row 5: [ 0,    r7,   r8  ]  bi, knee+ankle
//   row 1: [ 0,    r1,   0  ]  mono, knee       row 6: [ 0,   -r9,  -r10 ]  bi, knee+ankle
//   row 2: [ 0,    0,    r2 ]  mono, ankle      row 7: [-r11,  0,    0  ]  mono, hip
//   row 3: [ r3,   r4,   0  ]  bi, hip+knee     row 8: [ 0,   -r12,  0  ]  mono, knee
//   row 4: [-r5,  -r6,   0  ]  bi, hip+knee     row 9: [ 0,    0,   -r13 ]  mono, ankle
//
// Sign convention (the paper's): R = d(length)/d(theta), so a positive entry means the muscle's
// route lengthens when the joint extends; the paper calls such a muscle an extensor of that
// joint, because a positive active force f_a then produces an extending torque (tau = R^T f_a).
// Its passive spring, stretched by extension, resists it.
#pragma once

#include <array>
#include <string_view>

#include "shared/robot/robot_layout.h"

namespace ep::body {

inline constexpr int kJointsPerLeg = robot::kJointsPerLeg;
inline constexpr int kMusclesPerLeg = 10;
inline constexpr int kMomentArmCount = 14;

// One non-zero entry of R: R[muscle][joint] = sign * r[magnitude].
struct MomentArmEntry {
  int muscle;     // row of R, 0..9
  int joint;      // column of R: 0 hip, 1 knee, 2 ankle
  int magnitude;  // index k of r_k, 0..13
  int sign;       // +1 or -1
};

// The 14 non-zero entries in row-major order; magnitude indices run 0..13 in that order.
inline constexpr std::array<MomentArmEntry, kMomentArmCount> kMomentArmPattern = {{
    {0, 0, 0, +1},
    {1, 1, 1, +1},
    {2, 2, 2, +1},
    {3, 0, 3, +1},
    {3, 1, 4, +1},
    {4, 0, 5, -1},
    {4, 1, 6, -1},
    {5, 1, 7, +1},
    {5, 2, 8, +1},
    {6, 1, 9, -1},
    {6, 2, 10, -1},
    {7, 0, 11, -1},
    {8, 1, 12, -1},
    {9, 2, 13, -1},
}};

// Muscle names in row order; the model names its tendons "<name>_l" / "<name>_r".
// "extensor"/"flexor" follow the paper's sign convention described above.
inline constexpr std::array<std::string_view, kMusclesPerLeg> kMuscleNames = {
    "hip_extensor",    "knee_extensor",       "ankle_extensor",    "hip_knee_extensor",
    "hip_knee_flexor", "knee_ankle_extensor", "knee_ankle_flexor", "hip_flexor",
    "knee_flexor",     "ankle_flexor"};

// Sign of R[muscle][joint]: +1, -1, or 0 where the muscle does not span the joint.
constexpr int moment_arm_sign(int muscle, int joint) {
  for (const MomentArmEntry& entry : kMomentArmPattern) {
    if (entry.muscle == muscle && entry.joint == joint) return entry.sign;
  }
  return 0;
}

// Number of joints a muscle spans: 1 (mono-articular) or 2 (bi-articular).
constexpr int spanned_joint_count(int muscle) {
  int count = 0;
  for (int joint = 0; joint < kJointsPerLeg; ++joint) count += moment_arm_sign(muscle, joint) != 0;
  return count;
}

}  // namespace ep::body
