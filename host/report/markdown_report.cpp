#include "host/report/markdown_report.h"

#include "host/common/number_text.h"
#include "host/report/report_tables.h"
#include "host/report/robustness_figures.h"

namespace ep::report {

std::string markdown_table(const std::vector<std::string>& header, const TableRows& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string text = "|";
    for (const std::string& cell : cells) text += " " + cell + " |";
    return text + "\n";
  };
  std::string text = line(header) + "|";
  for (std::size_t column = 0; column < header.size(); ++column) text += "---|";
  text += "\n";
  for (const std::vector<std::string>& row : rows) text += line(row);
  return text;
}

std::string report_markdown(const ReportInput& input, const std::string& figures) {
  std::string text = "# " + input.title + "\n\nRegenerate with `" + input.command + "`. " +
                     report_scope_sentence(input, "q_T", true) + "\n\n";
  if (!input.experiments.empty()) {
    text += "## The paper's claims and this report\n\n" +
            markdown_table(claims_table_header(), claims_table_rows(input)) + "\n";
  }
  if (!input.summary_svg.empty()) {
    text += "## Network size summary\n\n![distance and success per size](" + figures +
            "/size_summary.svg)\n\n";
  }
  if (!input.distance_by_size_svg.empty()) {
    text += "## Distance against neurons per layer\n\n![distance against neurons per layer](" +
            figures + "/distance_by_size.svg)\n\n";
  }
  if (input.experiments.size() > 1) {
    text += "## Final designs of every sweep\n\n" +
            markdown_table(all_sweeps_table_header(), all_sweeps_table_rows(input)) + "\n";
  }
  for (const ExperimentSection& section : input.experiments) {
    const experiment::SweepPlan& plan = section.results.setup.plan;
    const std::string letter(experiment::experiment_letter(plan.experiment));
    text += "## " + section.heading + "\n\n" + std::string(experiment::protocol_name(plan.protocol)) +
            " protocol: " + std::to_string(plan.seeds) + " seeds x " +
            std::to_string(plan.iterations) + " iterations per network size.\n\n";
    text += "![training curves " + (section.label.empty() ? letter : section.label) + "](" +
            figures + "/" + curves_file_name(section) + ")\n\n";
    text += markdown_table(group_table_header(), group_table_rows(section.groups)) + "\n";
    const std::string judging = judging_text(section.groups);
    if (!judging.empty()) text += judging + "\n\n";
    const std::string passed_over = passed_over_text(section.groups);
    if (!passed_over.empty()) text += passed_over + "\n\n";
  }
  if (input.body) {
    const BodySection& body = *input.body;
    text += "## Experiment B: the co-designed body of the single neuron\n\nBest single-neuron run "
            "by distance on unseen seeds: `" +
            body.design_label + "` (" + fixed_text(body.mean_distance_m, 2) + " m, " +
            fixed_text(100 * body.success_rate, 0) +
            "% success). R [m] and K as in the paper's Eq. (21):\n\n```\n" + body.matrices_text +
            "```\n\n![leg drawing](" + figures + "/leg_single_neuron.svg)\n";
    if (!body.gif.empty()) {
      text += "\n![the design walking](" + figures + "/single_neuron_walking.gif)\n";
    }
  }
  if (input.robustness) {
    text += "\n" + robustness_markdown(input.robustness->result, input.robustness->design,
                                       input.robustness->command, 2, figures + "/");
  }
  return text;
}

}  // namespace ep::report
