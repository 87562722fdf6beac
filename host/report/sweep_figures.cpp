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
      if (index < group.generation_mean_distance_m.size()) {
        y_low = std::min(y_low, group.generation_mean_distance_m[index]);
      }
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
    std::vector<Point> generation_mean;
    for (std::size_t index = 0; index < group.iteration.size(); ++index) {
      const double x = group.iteration[index];
      band.push_back(
          frame.at(x, group.best_distance_mean_m[index] + group.best_distance_std_m[index]));
      mean.push_back(frame.at(x, group.best_distance_mean_m[index]));
      if (index < group.generation_mean_distance_m.size()) {
        generation_mean.push_back(frame.at(x, group.generation_mean_distance_m[index]));
      }
    }
    for (std::size_t index = group.iteration.size(); index-- > 0;) {
      band.push_back(frame.at(group.iteration[index], group.best_distance_mean_m[index] -
                                                          group.best_distance_std_m[index]));
    }
    const std::string& color = series_color(0);
    svg.polygon(band, color, 0.2);
    svg.polyline(generation_mean, {color, 1.2, "2,2", 1.0});
    svg.polyline(mean, {color, 1.8, "", 1.0});
  }
  svg.text({kMarginLeft, svg.height() - 14},
           "Best candidate's distance per generation: mean over seeds (line), +-1 standard "
           "deviation (band); dotted: the generation's mean over its candidates; dashed: "
           "success, " +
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

std::string distance_by_size_svg(std::span<const NamedStatistics> experiments,
                                 double success_distance_m) {
  // x is log2 of the neurons per layer, so that the paper's doubling widths sit evenly.
  int widest = 1;
  double y_low = 0;
  double y_high = 1.2 * success_distance_m;
  for (const NamedStatistics& named : experiments) {
    for (const experiment::GroupStatistics& group : named.groups) {
      widest = std::max(widest, group.neurons_per_layer);
      if (group.runs_evaluated == 0) continue;
      y_low = std::min(y_low, group.final_distance_mean_m - group.final_distance_std_m);
      y_high = std::max(y_high, group.final_distance_mean_m + group.final_distance_std_m);
    }
  }
  const double doublings = std::max(1.0, std::ceil(std::log2(double(widest))));
  const double plot_width = std::max(520.0, 70.0 * (doublings + 1));
  const double legend_height = 16.0 * double(experiments.size());
  SvgDocument svg(kMarginLeft + plot_width + 70, kMarginTop + kPanelHeight + 70 + legend_height);
  svg.title("Distance at the last iteration against neurons per hidden layer");
  svg.text({svg.width() / 2, 24},
           "Distance against neurons per hidden layer (cf. the paper's Fig. 5)", 15,
           TextAnchor::middle, "#000", 0, true);
  ChartFrame frame =
      make_frame(kMarginLeft, kMarginTop, plot_width, kPanelHeight, 0, doublings, y_low, y_high);
  // Ticks at the widths themselves, not at nice log2 values.
  frame.x_min = -0.25;
  frame.x_max = doublings + 0.25;
  const Stroke grid{"#ddd", 0.8, "", 1.0};
  const Stroke border{"#444", 1.0, "", 1.0};
  for (double tick : nice_ticks(frame.y_min, frame.y_max, 5)) {
    const Point at = frame.at(frame.x_min, tick);
    svg.line(at, frame.at(frame.x_max, tick), grid);
    svg.text({at.x - 5, at.y + 3.5}, fixed_text(tick, 0), 10, TextAnchor::end, "#333");
  }
  for (int power = 0; power <= int(doublings); ++power) {
    const Point at = frame.at(power, frame.y_min);
    svg.text({at.x, at.y + 14}, std::to_string(1 << power), 10, TextAnchor::middle, "#333");
  }
  svg.rectangle(frame.left, frame.top, frame.width, frame.height, "none", &border);
  svg.text({kMarginLeft + plot_width / 2, kMarginTop + kPanelHeight + 32},
           "neurons per hidden layer", 11, TextAnchor::middle);
  svg.text({kMarginLeft - 34, kMarginTop + kPanelHeight / 2}, "distance [m]", 11,
           TextAnchor::middle, "#000", -90);
  svg.line(frame.at(frame.x_min, success_distance_m), frame.at(frame.x_max, success_distance_m),
           {"#888", 1.0, "5,4", 1.0});
  for (std::size_t series = 0; series < experiments.size(); ++series) {
    const std::string& color = series_color(series);
    std::vector<Point> line;
    for (const experiment::GroupStatistics& group : experiments[series].groups) {
      if (group.runs_evaluated == 0) continue;
      const Point at =
          frame.at(std::log2(double(group.neurons_per_layer)), group.final_distance_mean_m);
      line.push_back(at);
      if (group.runs_evaluated > 1) {
        const double x = std::log2(double(group.neurons_per_layer));
        svg.line(frame.at(x, group.final_distance_mean_m + group.final_distance_std_m),
                 frame.at(x, group.final_distance_mean_m - group.final_distance_std_m),
                 {color, 1.0, "", 1.0});
      }
      svg.circle(at, 3.5, color);
    }
    if (line.size() > 1) svg.polyline(line, {color, 1.6, "", 1.0});
    const double legend_y = kMarginTop + kPanelHeight + 56 + 16.0 * double(series);
    svg.rectangle(kMarginLeft, legend_y - 9, 12, 12, color);
    svg.text({kMarginLeft + 18, legend_y + 1}, experiments[series].name, 11);
  }
  svg.text({kMarginLeft, svg.height() - 8},
           "Each run's best design on 10 unseen initial-angle seeds, mean over seeds (bar: +-1 "
           "sd); dashed: success, " +
               fixed_text(success_distance_m, 0) + " m.",
           10, TextAnchor::start, "#444");
  return svg.str();
}

}  // namespace ep::report
