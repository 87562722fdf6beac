// The equivalence transform of the body network (paper Eq. 17-20, corrected; docs/design.md 5.5).
//
// For any a > 0:  R' = a R,  K' = a^(-3/2) K,  b' = a b,  f_a' = f_a / a  leaves tau unchanged
// for every theta. Proof: ReLU2(c x) = c^2 ReLU2(x) for c > 0, so
//   R'^T ReLU2(K'(R' theta + b')) = a * (a^(-3/2) * a)^2 * R^T ReLU2(K(R theta + b))
//                                 = R^T ReLU2(K(R theta + b)),
// and R'^T f_a' = R^T f_a only when f_a' = f_a / a. The paper's Eq. (20) prints
// f_a' = a^(-3/2) f_a, which does not keep tau; its own footnote's second line has f_a / a.
//
// Use: a = max_allowed_radius / max(R) scales the largest pulley down to a manufacturing bound.
#pragma once

#include <array>
#include <cmath>
#include <concepts>

#include "shared/body/body_network.h"

namespace ep::body {

// The scaled body (R', K', b') for scale a > 0.
template <std::floating_point Scalar>
BodyDesign<Scalar> scale_body_design(const BodyDesign<Scalar>& design, Scalar scale) {
  const Scalar stiffness_factor = Scalar(1) / (scale * std::sqrt(scale));  // a^(-3/2)
  BodyDesign<Scalar> scaled = design;
  for (Scalar& value : scaled.moment_arm_m) value *= scale;
  for (Scalar& value : scaled.stiffness) value *= stiffness_factor;
  for (Scalar& value : scaled.bias_m) value *= scale;
  return scaled;
}

// f_a' = f_a / a: the active forces that, on the scaled body, give the original torques.
template <std::floating_point Scalar>
constexpr MuscleVector<Scalar> scale_active_force_n(const MuscleVector<Scalar>& active_force_n,
                                                    Scalar scale) {
  MuscleVector<Scalar> scaled = active_force_n;
  for (Scalar& value : scaled) value /= scale;
  return scaled;
}

// l_0 = l(0) - b [m]: natural lengths from the route lengths at the zero posture and the bias of
// the (scaled) body actually built. A value <= 0 means the design cannot be built as routed.
template <typename Scalar>
constexpr MuscleVector<Scalar> natural_length_m(const MuscleVector<Scalar>& route_length_at_zero_m,
                                                const MuscleVector<Scalar>& bias_m) {
  MuscleVector<Scalar> length{};
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    length[muscle] = route_length_at_zero_m[muscle] - bias_m[muscle];
  }
  return length;
}

}  // namespace ep::body
