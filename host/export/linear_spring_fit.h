// The linear spring a workshop can buy in place of a muscle's one-sided quadratic spring
// (f = kappa max(0, z)^2, kappa = k^2): the rate, initial tension and free length
// (host/sim/linear_spring.h) whose force is nearest the quadratic one, in least squares over the
// extensions the muscle meets while the design walks.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "host/export/calibration.h"
#include "host/sim/linear_spring.h"
#include "shared/body/body_network.h"

namespace ep {

// Per leg and muscle row, the extension z = R theta + b [m] at each walked posture (the first
// six values of each observation are the joint angles, host/control/observation.h).
using LegExtensions =
    std::array<std::array<std::vector<double>, body::kMusclesPerLeg>, robot::kLegCount>;
LegExtensions walking_extensions_m(const body::LegBody<double>& leg_body,
                                   const ObservationSet& walks);

// The least-squares linear spring for a quadratic one of `stiffness` k [sqrt(N)/m] over the
// `extensions_m` it meets; rate and initial tension are never negative. A spring slack in
// every sample gets the quadratic's own free extension 0 and no rate: it stays slack too.
LinearSpring fit_linear_spring(double stiffness, std::span<const double> extensions_m);

// Both legs' springs of `body`, fitted over `walks`, in the body's units.
LegLinearSprings fit_linear_springs(const body::BodyDesign<double>& body,
                                    const ObservationSet& walks);

}  // namespace ep
