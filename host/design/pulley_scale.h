// The pulley scale a of the equivalence transform (docs/design.md 5.6): the factor that makes a
// design's largest pulley a given radius. The exporter scales a design by it, and a built
// robot's tolerances, stated in built units, map back to the design through it.
#pragma once

#include "shared/body/body_network.h"

namespace ep {

// max_k r_k [m]: the largest pulley radius of the body.
double largest_moment_arm_m(const body::BodyDesign<double>& body);

// a = max_radius_m / max_k r_k. Throws InputError when the body has no positive moment arm or
// `max_radius_m` is not positive.
double pulley_scale_for_radius(const body::BodyDesign<double>& body, double max_radius_m);

}  // namespace ep
