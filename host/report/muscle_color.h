// The one color scale of muscles in drawings and renderings (the paper's Fig. 6): orange, its
// intensity by stiffness relative to the stiffest buildable muscle; unbuildable muscles grey.
#pragma once

#include <array>
#include <string>

#include "shared/body/body_network.h"

namespace ep::report {

struct Rgb {
  double red, green, blue;  // 0..1
};

inline constexpr Rgb kUnbuildableMuscleColor = {0.6, 0.6, 0.6};

// Per muscle (row order): its color, from pale (softest) to dark orange-brown (stiffest).
std::array<Rgb, body::kMusclesPerLeg> muscle_colors(const body::BodyDesign<double>& design);

// "#rrggbb".
std::string hex_color(const Rgb& color);

}  // namespace ep::report
