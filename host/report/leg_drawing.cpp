#include "host/report/leg_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/common/number_text.h"
#include "host/report/muscle_color.h"
#include "host/report/svg_document.h"

namespace ep::report {
namespace {

constexpr double kPanelWidth = 340;
constexpr double kPanelHeight = 420;
constexpr double kLegendHeight = 150;

}  // namespace

std::string leg_drawing_svg(const LegGeometry& geometry, const body::BodyDesign<double>& design,
                            const std::string& title) {
  SvgDocument svg(2 * kPanelWidth, 40 + kPanelHeight + kLegendHeight);
  svg.title(title);
  svg.text({kPanelWidth, 24}, title, 15, TextAnchor::middle, "#000", 0, true);
  // One scale for both panels, fitted to every point of the leg.
  double x_low = 0, x_high = 0, z_low = 0, z_high = 0;
  auto extend = [&](const SagittalPoint& point) {
    x_low = std::min(x_low, point.x_m);
    x_high = std::max(x_high, point.x_m);
    z_low = std::min(z_low, point.z_m);
    z_high = std::max(z_high, point.z_m);
  };
  for (const SagittalPoint& point : geometry.chain) extend(point);
  for (const auto& route : geometry.muscle_route) {
    for (const SagittalPoint& point : route) extend(point);
  }
  const double margin = 30;
  const double scale = std::min((kPanelWidth - 2 * margin) / std::max(1e-6, x_high - x_low),
                                (kPanelHeight - 2 * margin) / std::max(1e-6, z_high - z_low));
  const std::array<Rgb, body::kMusclesPerLeg> colors = muscle_colors(design);
  for (int panel = 0; panel < 2; ++panel) {
    const bool biarticular = panel == 1;
    const double origin_x = panel * kPanelWidth + kPanelWidth / 2 - scale * (x_low + x_high) / 2;
    const double origin_y = 40 + kPanelHeight / 2 + scale * (z_low + z_high) / 2;
    auto at = [&](const SagittalPoint& point) {
      return Point{origin_x + scale * point.x_m, origin_y - scale * point.z_m};
    };
    svg.text({panel * kPanelWidth + kPanelWidth / 2, 52},
             biarticular ? "bi-articular muscles" : "mono-articular muscles", 12,
             TextAnchor::middle, "#333", 0, true);
    std::vector<Point> bones;
    for (const SagittalPoint& point : geometry.chain) bones.push_back(at(point));
    svg.polyline(bones, {"#9aa0a6", 9, "", 1.0});
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      if ((body::spanned_joint_count(muscle) == 2) != biarticular) continue;
      std::vector<Point> route;
      for (const SagittalPoint& point : geometry.muscle_route[std::size_t(muscle)]) {
        route.push_back(at(point));
      }
      const std::string color = hex_color(colors[std::size_t(muscle)]);
      svg.polyline(route, body::muscle_buildable(design, muscle) ? Stroke{color, 4.5, "", 1.0}
                                                                 : Stroke{color, 2.5, "4,3", 1.0});
      if (!route.empty()) {
        const Point middle = route[route.size() / 2];
        svg.text({middle.x + 6, middle.y - 4}, std::to_string(muscle + 1), 11, TextAnchor::start,
                 "#222", 0, true);
      }
    }
    const Stroke joint_outline{"#333", 1.5, "", 1.0};
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      svg.circle(at(geometry.chain[std::size_t(joint)]), 6, "#fff", &joint_outline);
    }
  }
  const double legend_top = 40 + kPanelHeight + 8;
  svg.text({20, legend_top + 4}, "muscle, k [sqrt(N)/m] and moment arms [mm]:", 11,
           TextAnchor::start, "#333", 0, true);
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    const std::size_t row = std::size_t(muscle);
    const double x = 20 + (muscle / 5) * kPanelWidth;
    const double y = legend_top + 24 + 20 * (muscle % 5);
    const bool buildable = body::muscle_buildable(design, muscle);
    svg.rectangle(x, y - 9, 16, 10, hex_color(colors[row]));
    std::string arms;
    for (const body::MomentArmEntry& entry : body::kMomentArmPattern) {
      if (entry.muscle != muscle) continue;
      if (!arms.empty()) arms += ", ";
      arms += fixed_text(1e3 * entry.sign * design.moment_arm_m[std::size_t(entry.magnitude)], 1);
    }
    svg.text({x + 22, y},
             std::to_string(muscle + 1) + " " + std::string(body::kMuscleNames[row]) + "  k " +
                 fixed_text(design.stiffness[row], 0) + "  R " + arms +
                 (buildable ? "" : "  (not buildable)"),
             10, TextAnchor::start, "#222");
  }
  return svg.str();
}

}  // namespace ep::report
