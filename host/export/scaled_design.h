// The equivalence transform applied to a whole design (docs/design.md 5.5, corrected Eq. 20):
// the body becomes R' = aR, K' = a^(-3/2) K, b' = ab, and the controller's active-force output
// layer is divided by a so that it emits f_a' = f_a / a. Every state then gives the same joint
// torques, so the scaled design walks as the trained one while its pulleys meet a size bound.
#pragma once

#include "host/design/design.h"
#include "host/design/pulley_scale.h"

namespace ep {

// The design with the transform for `scale` (a > 0) applied. An embodied design only: throws
// InputError for a conventional one.
Design scaled_design(const Design& design, double scale);

}  // namespace ep
