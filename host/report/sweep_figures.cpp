#include "host/report/sweep_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/common/number_text.h"
#include "host/report/chart_axes.h"
#include "host/report/svg_document.h"

namespace ep::report {
namespace {

constexpr double kPanelWidth = 250;
constexpr double kPanelHeight = 170;
constexpr double kMarginLeft = 60;
constexpr double kMarginTop = 60;
constexpr double kGapX = 60;
constexpr double kGapY = 70;

}  // namespace

std::string training_curves_svg(std::span<const experiment::GroupStatistics> groups,
                                const std::string& title, double success_distance_m) {
  const int columns = 3;
  const int rows = std::max(1, int((groups.size() + columns - 1) / columns));
  SvgDocument svg(kMarginLeft + columns * (kPanelWidth + kGapX),
                  kMarginTop + rows * (kPanelHeight + kGapY));
  svg.title(title);
  svg.text({svg.width() / 2, 24}, title, 15, TextAnchor::middle, "#000", 0, true);
  // One y range for every panel, so that sizes compare at a glance.
  double y_low = 0;
  // Headroom above the success line, so that it never sits on the frame.
  double y_high = 1.2 * success_distance_m;
  int x_high = 1;
  for (const experiment::GroupStatistics& group : groups) {
    for (std::size_t index = 0; index < group.iteration.size(); ++index) {
      y_low = std::min(y_low, group.best_distance_mean_m[index] - group.best_distance_std_m[index]);
      y_high =
          std::max(y_high, group.best_distance_mean_m[index] + group.best_distance_std_m[index]);
      x_high = std::max(x_high, group.iteration[index]);
    }
  }
  for (std::size_t panel = 0; panel < groups.size(); ++panel) {
    const experiment::GroupStatistics& group = groups[panel];
    const double left = kMarginLeft + double(panel % columns) * (kPanelWidth + kGapX);
    const double top = kMarginTop + double(panel / columns) * (kPanelHeight + kGapY);
    const ChartFrame frame =
        make_frame(left, top, kPanelWidth, kPanelHeight, 0, x_high, y_low, y_high);
    const std::string heading = "N = " + group.label + " (" + std::to_string(group.runs) +
                                (group.runs == 1 ? " seed)" : " seeds)");
    draw_axes(svg, frame, heading, "iteration", "distance [m]");
    svg.line(frame.at(frame.x_min, success_distance_m), frame.at(frame.x_max, success_distance_m),
             {"#888", 1.0, "5,4", 1.0});
    if (group.iteration.empty()) {
      svg.text({left + kPanelWidth / 2, top + kPanelHeight / 2}, "no iterations yet", 11,
               TextAnchor::middle, "#888");
      continue;
    }
    std::vector<Point> band;
    std::vector<Point> mean;
    for (std::size_t index = 0; index < group.iteration.size(); ++index) {
      const double x = group.iteration[index];
      band.push_back(
          frame.at(x, group.best_distance_mean_m[index] + group.best_distance_std_m[index]));
      mean.push_back(frame.at(x, group.best_distance_mean_m[index]));
    }
    for (std::size_t index = group.iteration.size(); index-- > 0;) {
      band.push_back(frame.at(group.iteration[index], group.best_distance_mean_m[index] -
                                                          group.best_distance_std_m[index]));
    }
    const std::string& color = series_color(0);
    svg.polygon(band, color, 0.2);
    svg.polyline(mean, {color, 1.8, "", 1.0});
  }
  svg.text({kMarginLeft, svg.height() - 14},
           "Best candidate's distance per generation: mean over seeds (line), +-1 standard "
           "deviation (band); dashed: success, " +
               fixed_text(success_distance_m, 0) + " m.",
           10, TextAnchor::start, "#444");
  return svg.str();
}

std::string size_summary_svg(std::span<const NamedStatistics> experiments,
                             double success_distance_m) {
  std::size_t sizes = 0;
  for (const NamedStatistics& named : experiments) sizes = std::max(sizes, named.groups.size());
  const double panel_width = std::max(300.0, 70.0 * double(sizes));
  SvgDocument svg(kMarginLeft + 2 * (panel_width + kGapX), kMarginTop + kPanelHeight + 110);
  svg.title("Distance at the last iteration and success rate per network size");
  svg.text({svg.width() / 2, 24}, "Last iteration, judged on 10 unseen seeds", 15,
           TextAnchor::middle, "#000", 0, true);
  double y_high = 1.2 * success_distance_m;
  for (const NamedStatistics& named : experiments) {
    for (const experiment::GroupStatistics& group : named.groups) {
      y_high = std::max(y_high, group.final_distance_mean_m + group.final_distance_std_m);
    }
  }
  const double slot = 1.0 / double(std::max<std::size_t>(1, experiments.size()));
  for (int panel = 0; panel < 2; ++panel) {
    const bool distance = panel == 0;
    const double left = kMarginLeft + panel * (panel_width + kGapX);
    ChartFrame frame = make_frame(left, kMarginTop, panel_width, kPanelHeight, 0, 1,
                                  distance ? 0 : 0, distance ? y_high : 100);
    frame.x_min = 0;
    frame.x_max = double(std::max<std::size_t>(1, sizes));
    const Stroke grid{"#ddd", 0.8, "", 1.0};
    const Stroke border{"#444", 1.0, "", 1.0};
    const std::vector<double> ticks = nice_ticks(frame.y_min, frame.y_max, 5);
    for (double tick : ticks) {
      const Point at = frame.at(0, tick);
      svg.line(at, frame.at(frame.x_max, tick), grid);
      svg.text({at.x - 5, at.y + 3.5}, fixed_text(tick, 0), 10, TextAnchor::end, "#333");
    }
    svg.rectangle(frame.left, frame.top, frame.width, frame.height, "none", &border);
    svg.text({left + panel_width / 2, kMarginTop - 8},
             distance ? "mean distance (error bar: sd over seeds)" : "success rate", 12,
             TextAnchor::middle, "#000", 0, true);
    svg.text({left - 34, kMarginTop + kPanelHeight / 2}, distance ? "distance [m]" : "success [%]",
             11, TextAnchor::middle, "#000", -90);
    if (distance) {
      svg.line(frame.at(0, success_distance_m), frame.at(frame.x_max, success_distance_m),
               {"#888", 1.0, "5,4", 1.0});
    }
    for (std::size_t series = 0; series < experiments.size(); ++series) {
      const NamedStatistics& named = experiments[series];
      const std::string& color = series_color(series);
      for (std::size_t index = 0; index < named.groups.size(); ++index) {
        const experiment::GroupStatistics& group = named.groups[index];
        const double x0 = double(index) + 0.1 + 0.8 * slot * double(series);
        const double x1 = x0 + 0.8 * slot;
        svg.text({frame.at((x0 + x1) / 2, 0).x, kMarginTop + kPanelHeight + 14 + 12 * series},
                 group.label, 9, TextAnchor::middle, color);
        if (group.runs_evaluated == 0) continue;
        const double value = distance ? group.final_distance_mean_m : 100.0 * group.success_rate;
        const Point top = frame.at(x0, std::max(0.0, value));
        const Point bottom = frame.at(x1, std::min(0.0, value));
        svg.rectangle(top.x, top.y, bottom.x - top.x, bottom.y - top.y, color);
        if (distance && group.runs_evaluated > 1) {
          const double middle = (x0 + x1) / 2;
          const Point high = frame.at(middle, value + group.final_distance_std_m);
          const Point low = frame.at(middle, value - group.final_distance_std_m);
          svg.line(high, low, {"#222", 1.2, "", 1.0});
          svg.line({high.x - 4, high.y}, {high.x + 4, high.y}, {"#222", 1.2, "", 1.0});
          svg.line({low.x - 4, low.y}, {low.x + 4, low.y}, {"#222", 1.2, "", 1.0});
        }
      }
    }
  }
  double legend_x = kMarginLeft;
  const double legend_y = kMarginTop + kPanelHeight + 60;
  for (std::size_t series = 0; series < experiments.size(); ++series) {
    svg.rectangle(legend_x, legend_y - 9, 12, 12, series_color(series));
    svg.text({legend_x + 18, legend_y + 1}, experiments[series].name, 11);
    legend_x += 40 + 7.0 * double(experiments[series].name.size());
  }
  svg.text(
      {kMarginLeft, legend_y + 24},
      "Each run's best design on 10 unseen initial-angle seeds. Success rate: the share of those "
      "episodes that pass " +
          fixed_text(success_distance_m, 0) + " m without falling, averaged over seeds.",
      10, TextAnchor::start, "#444");
  return svg.str();
}

}  // namespace ep::report
