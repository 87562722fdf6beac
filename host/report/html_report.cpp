#include "host/report/html_report.h"

#include <algorithm>
#include <cstdio>

#include "host/common/number_text.h"
#include "host/report/base64.h"
#include "host/report/report_tables.h"
#include "host/report/robustness_figures.h"
#include "host/report/svg_document.h"

namespace ep::report {
namespace {

// An inlined SVG document without its XML declaration.
std::string inline_svg(const std::string& svg) {
  const std::size_t start = svg.find("<svg");
  return start == std::string::npos ? std::string() : svg.substr(start);
}

std::string html_table(const std::vector<std::string>& header, const TableRows& rows) {
  std::string html = "<table><tr>";
  for (const std::string& cell : header) html += "<th>" + xml_escape(cell) + "</th>";
  html += "</tr>\n";
  for (const std::vector<std::string>& row : rows) {
    html += "<tr>";
    for (const std::string& cell : row) html += "<td>" + xml_escape(cell) + "</td>";
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

}  // namespace

std::string curves_file_name(const ExperimentSection& section) {
  std::string name = section.label;
  std::replace(name.begin(), name.end(), '/', '_');
  if (name.empty()) name = experiment::experiment_letter(section.results.setup.plan.experiment);
  return "training_curves_" + name + ".svg";
}

std::string report_html(const ReportInput& input) {
  std::string html =
      "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>" +
      xml_escape(input.title) +
      "</title>\n<style>\n"
      "body { font-family: 'DejaVu Sans', Helvetica, Arial, sans-serif; max-width: 1100px; "
      "margin: 2em auto; padding: 0 1em; color: #222; }\n"
      "table { border-collapse: collapse; margin: 1em 0; }\n"
      "th, td { border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: left; }\n"
      "th { background: #f3f3f3; }\n"
      "pre { background: #f8f8f8; padding: 0.8em; overflow-x: auto; }\n"
      "svg { max-width: 100%; height: auto; }\n"
      "figure { margin: 1em 0; }\n"
      "</style>\n</head>\n<body>\n<h1>" +
      xml_escape(input.title) + "</h1>\n<p>Regenerate with <code>" + xml_escape(input.command) +
      "</code>. " + report_scope_sentence(input, "q<sub>T</sub>", false) + "</p>\n";
  if (!input.experiments.empty()) {
    html += "<h2>The paper's claims and this report</h2>\n" +
            html_table(claims_table_header(), claims_table_rows(input));
  }
  if (!input.summary_svg.empty()) {
    html +=
        "<h2>Network size summary</h2>\n<figure>" + inline_svg(input.summary_svg) + "</figure>\n";
  }
  if (!input.distance_by_size_svg.empty()) {
    html += "<h2>Distance against neurons per layer</h2>\n<figure>" +
            inline_svg(input.distance_by_size_svg) + "</figure>\n";
  }
  if (input.experiments.size() > 1) {
    html += "<h2>Final designs of every sweep</h2>\n" +
            html_table(all_sweeps_table_header(), all_sweeps_table_rows(input));
  }
  for (const ExperimentSection& section : input.experiments) {
    const experiment::SweepPlan& plan = section.results.setup.plan;
    html += "<h2>" + xml_escape(section.heading) + "</h2>\n<p>" +
            std::string(experiment::protocol_name(plan.protocol)) +
            " protocol: " + std::to_string(plan.seeds) + " seeds &#215; " +
            std::to_string(plan.iterations) + " iterations per network size; folder <code>" +
            xml_escape(section.results.folder.string()) + "</code>.</p>\n";
    html += "<figure>" + inline_svg(section.curves_svg) + "</figure>\n";
    html += html_table(group_table_header(), group_table_rows(section.groups));
    const std::string judging = judging_text(section.groups);
    if (!judging.empty()) html += "<p>" + xml_escape(judging) + "</p>\n";
    const std::string passed_over = passed_over_text(section.groups);
    if (!passed_over.empty()) html += "<p>" + xml_escape(passed_over) + "</p>\n";
  }
  if (input.body) {
    const BodySection& body = *input.body;
    html +=
        "<h2>Experiment B: the co-designed body of the single neuron</h2>\n<p>Best "
        "single-neuron run by distance on unseen seeds: <code>" +
        xml_escape(body.design_label) + "</code> (" + (fixed_text(body.mean_distance_m, 2) + " m") +
        ", " + (fixed_text(100 * body.success_rate, 0) + "% success") +
        "). R [m] and K as in the paper's Eq. (21):</p>\n<pre>" + xml_escape(body.matrices_text) +
        "</pre>\n";
    html += "<figure>" + inline_svg(body.leg_svg) + "</figure>\n";
    if (!body.gif.empty()) {
      html += "<figure><img alt=\"the design walking\" src=\"data:image/gif;base64," +
              base64_encode(body.gif) +
              "\"/><figcaption>The design walking (ep render), seed 1000, unseen in "
              "training.</figcaption></figure>\n";
    }
  }
  if (input.robustness) {
    const RobustnessSection& robustness = *input.robustness;
    html += "<h2>Robustness of " + xml_escape(robustness.design) +
            " on built robots</h2>\n<p>Made by <code>" + xml_escape(robustness.command) +
            "</code>: each quantity of the variations file alone across its range, the rest as "
            "modelled; a value passes when every posture walks past " +
            fixed_text(robustness.result.success_distance_m, 0) + " m.</p>\n";
    html += html_table(robustness_table_header(), robustness_table_rows(robustness.result));
    html += "<p>" + xml_escape(monte_carlo_text(robustness.result)) + "</p>\n";
    if (!robustness.result.monte_carlo.factors.empty()) {
      html += html_table(monte_carlo_factor_header(), monte_carlo_factor_rows(robustness.result));
    }
    for (const std::string& figure : robustness.figures_svg) {
      html += "<figure>" + inline_svg(figure) + "</figure>\n";
    }
  }
  return html + "</body>\n</html>\n";
}

}  // namespace ep::report
