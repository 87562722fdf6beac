// Axes for the project's charts: "nice" tick values and a data-to-pixel mapping, drawn into an
// SvgDocument with grid lines, tick labels and axis titles.
#pragma once

#include <string>
#include <vector>

#include "host/report/svg_document.h"

namespace ep::report {

// About `target` round tick values (1, 2 or 5 times a power of ten) covering [low, high].
std::vector<double> nice_ticks(double low, double high, int target);

struct ChartFrame {
  double left, top, width, height;  // plot area in pixels
  double x_min, x_max, y_min, y_max;

  Point at(double x, double y) const;
};

// A frame whose ranges are widened to the nice ticks around the data range.
ChartFrame make_frame(double left, double top, double width, double height, double x_low,
                      double x_high, double y_low, double y_high);

// Border, grid, tick labels, the axis titles and a title above the plot area.
void draw_axes(SvgDocument& svg, const ChartFrame& frame, const std::string& title,
               const std::string& x_label, const std::string& y_label);

// The colors series take in order (color-blind safe, Okabe-Ito).
const std::string& series_color(std::size_t index);

}  // namespace ep::report
