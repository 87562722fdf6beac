#include "host/report/muscle_color.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ep::report {

std::array<Rgb, body::kMusclesPerLeg> muscle_colors(const body::BodyDesign<double>& design) {
  double stiffest = 0;
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    if (body::muscle_buildable(design, muscle)) {
      stiffest = std::max(stiffest, design.stiffness[std::size_t(muscle)]);
    }
  }
  constexpr Rgb kPale = {253 / 255.0, 224 / 255.0, 190 / 255.0};
  constexpr Rgb kDark = {166 / 255.0, 54 / 255.0, 3 / 255.0};
  std::array<Rgb, body::kMusclesPerLeg> colors{};
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    if (!body::muscle_buildable(design, muscle)) {
      colors[std::size_t(muscle)] = kUnbuildableMuscleColor;
      continue;
    }
    // The softest muscle keeps 15% intensity so that it stays visible on white.
    const double relative = stiffest > 0 ? design.stiffness[std::size_t(muscle)] / stiffest : 0;
    const double intensity = 0.15 + 0.85 * std::clamp(relative, 0.0, 1.0);
    colors[std::size_t(muscle)] = {kPale.red + (kDark.red - kPale.red) * intensity,
                                   kPale.green + (kDark.green - kPale.green) * intensity,
                                   kPale.blue + (kDark.blue - kPale.blue) * intensity};
  }
  return colors;
}

std::string hex_color(const Rgb& color) {
  auto byte = [](double value) { return int(std::lround(255 * std::clamp(value, 0.0, 1.0))); };
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", byte(color.red), byte(color.green),
                byte(color.blue));
  return buffer;
}

}  // namespace ep::report
