// One self-contained HTML page for sweeps (`ep report`): the training curves per experiment,
// the size summary, tables, the paper's claims beside what was measured, the trained body
// (matrices and leg drawing) and a GIF of it walking. SVG is inlined and the GIF embedded as
// base64, so the page reads offline as one file. The page is polyglot HTML5: also well-formed
// XML, so that it can be checked with an XML parser.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "host/experiment/robustness.h"
#include "host/experiment/sweep_results.h"

namespace ep::report {

struct ExperimentSection {
  std::string heading;  // "Experiment A: embodied controllers"
  // The sweep's folder relative to the report's, when the report holds more than one sweep of
  // an experiment (conditions side by side, e.g. "paper/C"); empty otherwise.
  std::string label;
  experiment::SweepResults results;
  std::vector<experiment::GroupStatistics> groups;
  std::string curves_svg;  // training_curves_svg
};

struct BodySection {
  std::string design_label;  // where the design came from, e.g. "runs/embodied_1_seed2"
  double mean_distance_m = 0;
  double success_rate = 0;
  std::string matrices_text;  // body_matrices_text
  std::string leg_svg;        // leg_drawing_svg
  std::string gif;            // the GIF file's bytes; empty when not rendered
};

// A robustness study found in the folder (robustness.json of `ep robustness --out`).
struct RobustnessSection {
  experiment::RobustnessResult result;
  std::string design;   // the design it judged
  std::string command;  // the command that made it
  std::vector<std::string> figures_svg;  // parameter_sweep_svg, one per swept quantity
};

struct ReportInput {
  std::string title;
  std::vector<ExperimentSection> experiments;
  std::string summary_svg;           // size_summary_svg
  std::string distance_by_size_svg;  // distance_by_size_svg
  std::optional<BodySection> body;
  std::optional<RobustnessSection> robustness;
  std::string command;  // how to regenerate the page
  double success_distance_m = 15;
  // The episode lengths the sweeps' distances were measured over, distinct, in increasing order
  // (empty: no sweep, e.g. a robustness study alone).
  std::vector<int> control_steps;
};

// The file name of a section's training curves in the figures folder: "training_curves_A.svg",
// or from its label, "training_curves_paper_C.svg".
std::string curves_file_name(const ExperimentSection& section);

std::string report_html(const ReportInput& input);

}  // namespace ep::report
