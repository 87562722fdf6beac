#include "host/report/report_tables.h"

#include <algorithm>
#include <optional>

#include "host/common/list_text.h"
#include "host/common/number_text.h"

namespace ep::report {
namespace {

std::string measured(const experiment::GroupStatistics& group) {
  return group.label + ": " + fixed_text(group.final_distance_mean_m, 1) + " m, " +
         fixed_text(100 * group.success_rate, 0) + "% success";
}

// Every evaluated group of every sweep of one experiment whose size label is among `labels`
// (all groups when `labels` is empty), each prefixed by its sweep's label so that a report of
// several conditions keeps them apart; "not measured" when there is none.
std::string measured_groups(const ReportInput& input, experiment::Experiment kind,
                            const std::vector<std::string>& labels) {
  std::string text;
  for (const ExperimentSection& section : input.experiments) {
    if (section.results.setup.plan.experiment != kind) continue;
    for (const experiment::GroupStatistics& group : section.groups) {
      if (!group.runs_evaluated) continue;
      if (!labels.empty() && std::find(labels.begin(), labels.end(), group.label) == labels.end()) {
        continue;
      }
      text += (text.empty() ? "" : "; ") + (section.label.empty() ? "" : section.label + " ") +
              measured(group);
    }
  }
  return text.empty() ? std::string("not measured") : text;
}

}  // namespace

std::vector<std::string> group_table_header() {
  return {"N",
          "parameters",
          "runs done",
          "distance [m], mean \u00b1 sd over seeds",
          "shortest [m]",
          "success",
          "fell",
          "motor power [W]",
          "largest RMS torque [N m]",
          "training time"};
}

TableRows group_table_rows(const std::vector<experiment::GroupStatistics>& groups) {
  TableRows rows;
  for (const experiment::GroupStatistics& group : groups) {
    const std::string done =
        std::to_string(group.runs_evaluated) + " / " + std::to_string(group.runs);
    if (group.runs_evaluated) {
      rows.push_back({group.label, std::to_string(group.parameters), done,
                      fixed_text(group.final_distance_mean_m, 2) + " \u00b1 " +
                          fixed_text(group.final_distance_std_m, 2),
                      fixed_text(group.final_distance_min_m, 2),
                      fixed_text(100 * group.success_rate, 0) + "%",
                      fixed_text(100 * group.fall_rate, 0) + "%", fixed_text(group.mean_power_w, 0),
                      group.max_rms_torque_nm ? fixed_text(*group.max_rms_torque_nm, 2)
                                              : std::string("\u2013"),
                      fixed_text(group.training_wall_s, 0) + " s"});
    } else {
      std::vector<std::string> row(group_table_header().size(), "\u2013");
      row[0] = group.label;
      row[2] = done;
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string judging_text(const std::vector<experiment::GroupStatistics>& groups) {
  std::optional<double> step;
  for (const experiment::GroupStatistics& group : groups) {
    if (!group.runs_evaluated) continue;
    if (!group.physics_step_s || (step && *step != *group.physics_step_s)) {
      return "Final designs judged on " + std::to_string(experiment::kEvaluationEpisodes) +
             " unseen postures at the step each run's evaluation.json records.";
    }
    step = group.physics_step_s;
  }
  if (!step) return "";
  return "Final designs judged on " + std::to_string(experiment::kEvaluationEpisodes) +
         " unseen postures at a " + fixed_text(1000 * *step, 2) + " ms physics step.";
}

std::string passed_over_text(const std::vector<experiment::GroupStatistics>& groups) {
  std::string candidates;
  for (const experiment::GroupStatistics& group : groups) {
    if (!group.passed_over) continue;
    candidates += (candidates.empty() ? "" : "; ") + group.label + ": " +
                  fixed_text(group.passed_over->validation_distance_m, 2) +
                  " m on the validation postures (generation " +
                  std::to_string(group.passed_over->iteration) + ")";
  }
  if (candidates.empty()) return "";
  return "The validated selection prefers a design whose joints stay within the motors' rated "
         "RMS torque to any above it, and so set aside these farther candidates above it: " +
         candidates + ".";
}

std::vector<std::string> all_sweeps_table_header() {
  std::vector<std::string> header = group_table_header();
  header.insert(header.begin(), "sweep");
  return header;
}

TableRows all_sweeps_table_rows(const ReportInput& input) {
  TableRows rows;
  for (const ExperimentSection& section : input.experiments) {
    for (std::vector<std::string>& row : group_table_rows(section.groups)) {
      row.insert(row.begin(), section.label);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::vector<std::string> claims_table_header() {
  return {"the paper says", "this report measured (last iteration, unseen seeds)"};
}

TableRows claims_table_rows(const ReportInput& input) {
  using experiment::Experiment;
  return {{"A single neuron with a co-designed body learns to walk (Fig. 3)",
           measured_groups(input, Experiment::embodied_sizes, {"[1]"})},
          {"Conventional two-layer networks need about 16 or more neurons (Fig. 5)",
           measured_groups(input, Experiment::conventional_sizes, {})},
          {"Embodied networks past 16 neurons learn slightly less efficiently",
           measured_groups(input, Experiment::embodied_sizes, {"[8]", "[16]", "[32]"})}};
}

double total_training_wall_s(const ReportInput& input) {
  double total = 0;
  for (const ExperimentSection& section : input.experiments) {
    for (const experiment::GroupStatistics& group : section.groups) total += group.training_wall_s;
  }
  return total;
}

std::string report_scope_sentence(const ReportInput& input, std::string_view q_t, bool hours) {
  std::string text;
  if (!input.control_steps.empty()) {
    std::vector<std::string> lengths;
    for (const auto steps : input.control_steps) lengths.push_back(std::to_string(steps));
    text = "Distances are " + std::string(q_t) + " over " + list_text(lengths) +
           " control steps; success";
  } else {
    text = "Success";
  }
  text += " means walking past " + fixed_text(input.success_distance_m, 0) + " m without falling.";
  if (!input.experiments.empty()) {
    const double total_s = total_training_wall_s(input);
    text += " Training time of all runs: " + fixed_text(total_s, 0) + " s";
    if (hours) text += " (" + fixed_text(total_s / 3600.0, 2) + " h)";
    text += ".";
  }
  return text;
}

}  // namespace ep::report
