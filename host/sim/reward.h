// The reward of the paper's Eq. (12)-(15), term by term:
//   r = q_T - (P_E + P_neg + P_L1)   [- P_T - P_R: a thermal term (reward.torque_weight) and a
//                                     buildability term (reward.pulley_ratio_weight)]
//   P_E   = alpha/T * sum_t sum_i |tau_t,i v_t,i|                 (accumulated by the episode)
//   P_neg = beta1 * sum |r_i| over r_i < 0 + beta2 * sum |k_i| over k_i < 0
//   P_L1  = gamma * sum r_i over r_i > 0
//   P_R   = pulley_ratio_weight * sum max(0, max_j r_j / max_pulley_ratio - r_i) over r_i > 0
// The paper writes P_neg and P_L1 over the elements of R; R's fixed sign pattern makes some of
// them negative by construction, so the constraint they enforce is on the magnitudes r_i
// (paper: "r_i > 0"), and that is what is penalized here.
#pragma once

#include <algorithm>
#include <cmath>

#include "host/config/run_config.h"
#include "shared/body/body_network.h"

namespace ep {

struct BodyPenalties {
  double negative_penalty;      // P_neg
  double l1_penalty;            // P_L1
  double pulley_ratio_penalty;  // P_R
};

inline BodyPenalties body_penalties(const body::BodyDesign<double>& design,
                                    const RewardConfig& reward) {
  double negative_moment_arm_m = 0.0;
  double positive_moment_arm_m = 0.0;
  for (double magnitude : design.moment_arm_m) {
    (magnitude < 0.0 ? negative_moment_arm_m : positive_moment_arm_m) += std::abs(magnitude);
  }
  double negative_stiffness = 0.0;
  for (double stiffness : design.stiffness) {
    if (stiffness < 0.0) negative_stiffness += -stiffness;
  }
  // The export scales the largest pulley to its largest radius; every other pulley must then
  // still be at least the smallest radius: r_i >= max r / ratio.
  double largest_moment_arm_m = 0.0;
  for (double magnitude : design.moment_arm_m) {
    largest_moment_arm_m = std::max(largest_moment_arm_m, magnitude);
  }
  const double smallest_buildable_m = largest_moment_arm_m / reward.max_pulley_ratio;
  double shortfall_m = 0.0;
  if (reward.pulley_ratio_weight > 0.0) {
    for (double magnitude : design.moment_arm_m) {
      if (magnitude > 0.0) shortfall_m += std::max(0.0, smallest_buildable_m - magnitude);
    }
  }
  return {reward.beta1 * negative_moment_arm_m + reward.beta2 * negative_stiffness,
          reward.gamma * positive_moment_arm_m, reward.pulley_ratio_weight * shortfall_m};
}

}  // namespace ep
