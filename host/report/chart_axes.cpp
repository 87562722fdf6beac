#include "host/report/chart_axes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "host/common/number_text.h"

namespace ep::report {
namespace {

std::string tick_text(double value, double step) {
  const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  return fixed_text(value, std::clamp(decimals, 0, 6));
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target) {
  if (!(high > low)) high = low + 1;
  const double raw = (high - low) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double tick = std::floor(low / step) * step; tick <= high + step * 1e-9; tick += step) {
    ticks.push_back(std::abs(tick) < step * 1e-9 ? 0.0 : tick);
  }
  if (ticks.back() < high - step * 1e-9) ticks.push_back(ticks.back() + step);
  return ticks;
}

Point ChartFrame::at(double x, double y) const {
  return {left + width * (x - x_min) / (x_max - x_min),
          top + height * (1.0 - (y - y_min) / (y_max - y_min))};
}

ChartFrame make_frame(double left, double top, double width, double height, double x_low,
                      double x_high, double y_low, double y_high) {
  const std::vector<double> x = nice_ticks(x_low, x_high, 5);
  const std::vector<double> y = nice_ticks(y_low, y_high, 5);
  return {left, top, width, height, x.front(), x.back(), y.front(), y.back()};
}

void draw_axes(SvgDocument& svg, const ChartFrame& frame, const std::string& title,
               const std::string& x_label, const std::string& y_label) {
  const Stroke grid{"#ddd", 0.8, "", 1.0};
  const Stroke border{"#444", 1.0, "", 1.0};
  const std::vector<double> x_ticks = nice_ticks(frame.x_min, frame.x_max, 5);
  const std::vector<double> y_ticks = nice_ticks(frame.y_min, frame.y_max, 5);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1;
  for (double tick : x_ticks) {
    if (tick < frame.x_min - 1e-9 || tick > frame.x_max + 1e-9) continue;
    const Point bottom = frame.at(tick, frame.y_min);
    svg.line(bottom, frame.at(tick, frame.y_max), grid);
    svg.text({bottom.x, bottom.y + 14}, tick_text(tick, x_step), 10, TextAnchor::middle, "#333");
  }
  for (double tick : y_ticks) {
    if (tick < frame.y_min - 1e-9 || tick > frame.y_max + 1e-9) continue;
    const Point left = frame.at(frame.x_min, tick);
    svg.line(left, frame.at(frame.x_max, tick), grid);
    svg.text({left.x - 5, left.y + 3.5}, tick_text(tick, y_step), 10, TextAnchor::end, "#333");
  }
  svg.rectangle(frame.left, frame.top, frame.width, frame.height, "none", &border);
  svg.text({frame.left + frame.width / 2, frame.top - 8}, title, 12, TextAnchor::middle, "#000", 0,
           true);
  svg.text({frame.left + frame.width / 2, frame.top + frame.height + 30}, x_label, 11,
           TextAnchor::middle);
  svg.text({frame.left - 34, frame.top + frame.height / 2}, y_label, 11, TextAnchor::middle, "#000",
           -90);
}

const std::string& series_color(std::size_t index) {
  static const std::array<std::string, 7> kColors = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                     "#E69F00", "#56B4E9", "#000000"};
  return kColors[index % kColors.size()];
}

}  // namespace ep::report
