#include "host/report/identification_figures.h"

#include <algorithm>
#include <cmath>

#include "host/common/number_text.h"
#include "host/report/chart_axes.h"
#include "host/report/svg_document.h"

namespace ep::report {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 190, kMargin = 60;

// Every `stride`-th point of a joint's series, at most about 1000 a line.
std::vector<Point> series(const ChartFrame& frame, const std::vector<double>& time_s,
                          const std::vector<JointArray>& angles, std::size_t joint) {
  std::vector<Point> points;
  const std::size_t stride = std::max<std::size_t>(1, time_s.size() / 1000);
  for (std::size_t index = 0; index < time_s.size(); index += stride) {
    points.push_back(frame.at(time_s[index], angles[index][joint]));
  }
  return points;
}

}  // namespace

std::string check_angles_svg(const identify::CheckPrediction& check) {
  const int columns = 2, rows = 3;
  SvgDocument svg(columns * (kPanelWidth + kMargin) + kMargin,
                  rows * (kPanelHeight + kMargin) + kMargin + 30);
  svg.title("Joint angles on the check segment, which the fit did not use: logged, the model as "
            "designed, and the identified robot");
  const double end_s = check.time_s.empty() ? 1.0 : check.time_s.back();
  for (std::size_t joint = 0; joint < std::size_t(robot::kActuatedJointCount); ++joint) {
    // Left leg in the left column, right leg in the right one.
    const double left = kMargin + double(joint / 3) * (kPanelWidth + kMargin);
    const double top = 30 + kMargin * 0.6 + double(joint % 3) * (kPanelHeight + kMargin);
    double low = 1e9, high = -1e9;
    for (const auto* angles : {&check.logged_rad, &check.nominal_rad, &check.identified_rad}) {
      for (const JointArray& value : *angles) {
        low = std::min(low, value[joint]);
        high = std::max(high, value[joint]);
      }
    }
    if (!(high > low)) {
      low -= 0.1;
      high += 0.1;
    }
    const ChartFrame frame = make_frame(left, top, kPanelWidth, kPanelHeight, 0.0, end_s, low, high);
    const std::string name(robot::kActuatedJointNames[joint]);
    draw_axes(svg, frame,
              name + ": RMS model " + fixed_text(check.nominal_rms_per_joint_rad[joint], 4) +
                  " rad, identified " + fixed_text(check.identified_rms_per_joint_rad[joint], 4),
              "time into the check segment [s]", "angle [rad]");
    svg.polyline(series(frame, check.time_s, check.nominal_rad, joint),
                 Stroke{series_color(1), 1.2, "", 0.9});
    svg.polyline(series(frame, check.time_s, check.logged_rad, joint), Stroke{"#000", 2.2, "", 0.6});
    svg.polyline(series(frame, check.time_s, check.identified_rad, joint),
                 Stroke{series_color(2), 1.2, "4 2", 1.0});
  }
  const double legend_y = 20;
  const std::pair<std::string, std::string> legend[] = {
      {"#000", "logged"}, {series_color(1), "the model as designed"},
      {series_color(2), "the identified robot"}};
  double x = kMargin;
  for (const auto& [color, label] : legend) {
    svg.line({x, legend_y}, {x + 24, legend_y}, Stroke{color, 2.5, "", 1.0});
    svg.text({x + 30, legend_y + 4}, label, 12);
    x += 200;
  }
  return svg.str();
}

std::string identification_markdown(const identify::Identification& result,
                                    const std::string& command) {
  std::string text = "# Identification\n\n`" + command + "`\n\n";
  text += "The robot's stand recording fitted by the stand model. Absolute scale: " +
          result.scale_reference + ". The fit " +
          (result.converged ? "converged" : "did not converge") + " in " +
          std::to_string(result.iterations) + " iterations; joint-angle residual " +
          fixed_text(result.fit_rms_rad, 5) + " rad RMS over the fit windows.\n\n";
  text += "On the check segment, which the fit did not use: the model as designed predicts the "
          "joint angles to " +
          fixed_text(result.check.nominal_rms_rad, 4) + " rad RMS, the identified robot to " +
          fixed_text(result.check.identified_rms_rad, 4) +
          " rad (check_angles.svg).\n\nLatency: " + std::to_string(result.latency_periods) +
          " control periods (cost at each candidate from the prior's least:";
  for (const double cost : result.latency_costs) text += " " + fixed_text(cost, 1);
  text += ").\n\n## Quantities\n\n| quantity | unit | prior | estimate | +- 1 sigma | identified |\n"
          "|---|---|---|---|---|---|\n";
  for (const identify::QuantityEstimate& quantity : result.quantities) {
    const bool fitted = !quantity.unit.empty();
    text += "| " + quantity.name + " | " + quantity.unit + " | " +
            (fitted ? "[" + fixed_text(quantity.prior.min, 3) + ", " +
                          fixed_text(quantity.prior.max, 3) + "]"
                    : std::string("as in the prior")) +
            " | " + (fitted ? fixed_text(quantity.estimate, 4) : std::string("-")) + " | " +
            (fitted ? fixed_text(quantity.uncertainty, 4) : std::string("-")) + " | " +
            (quantity.identified ? std::string("yes") : "no: " + quantity.why) + " |\n";
  }
  text += "\n## What the springs come to at each joint\n\nThe lumped stiffness -d tau / d theta "
          "of the passive torque about the plan's centre posture.\n\n"
          "| joint | stiffness [N m/rad] | +- 1 sigma |\n|---|---|---|\n";
  for (const identify::QuantityEstimate& lumped : result.lumped_stiffness) {
    text += "| " + lumped.name + " | " + fixed_text(lumped.estimate, 2) + " | " +
            fixed_text(lumped.uncertainty, 2) + " |\n";
  }
  return text;
}

}  // namespace ep::report
