// A linear extension spring with initial tension, as a spring maker sells it: no force below
// its free length, then its preload plus its rate times the stretch beyond. What a workshop
// can buy in place of a muscle's one-sided quadratic spring (host/export/linear_spring_fit.h).
#pragma once

#include <array>

#include "shared/body/body_network.h"
#include "shared/robot/robot_layout.h"

namespace ep {

// Lengths as the muscle's extension z = R theta + b from the quadratic spring's natural
// length [m], forces [N], in the units of the body it belongs to.
struct LinearSpring {
  double rate_n_per_m = 0;
  double preload_n = 0;         // initial tension, the force as the spring starts to stretch
  double free_extension_m = 0;  // z at which it starts to pull (its free length - l_0)

  double tension_n(double extension_m) const {
    return extension_m > free_extension_m
               ? preload_n + rate_n_per_m * (extension_m - free_extension_m)
               : 0.0;
  }
};

// Per leg (left, right) and muscle row.
using LegLinearSprings =
    std::array<std::array<LinearSpring, body::kMusclesPerLeg>, robot::kLegCount>;

}  // namespace ep
