#include "host/report/report_tables.h"

#include <algorithm>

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
  return {"N", "parameters", "runs done", "distance [m], mean \u00b1 sd over seeds", "success",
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
                      fixed_text(100 * group.success_rate, 0) + "%",
                      fixed_text(group.training_wall_s, 0) + " s"});
    } else {
      rows.push_back({group.label, "\u2013", done, "\u2013", "\u2013", "\u2013"});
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

}  // namespace ep::report
