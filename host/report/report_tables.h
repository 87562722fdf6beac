// The tables of a sweep report as plain text cells, one definition for both renderings: the
// HTML page (html_report.h) and the Markdown summary (markdown_report.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "host/report/html_report.h"

namespace ep::report {

using TableRows = std::vector<std::vector<std::string>>;

// Per network size: N, parameters, runs done, distance mean ± sd and shortest, success, falls,
// motor power, largest RMS joint torque, training time.
std::vector<std::string> group_table_header();
TableRows group_table_rows(const std::vector<experiment::GroupStatistics>& groups);
// One sentence on how the groups' final designs were judged (episodes, physics step); empty
// when none is evaluated.
std::string judging_text(const std::vector<experiment::GroupStatistics>& groups);
// One sentence naming, per group, the farther candidate above the rated torque that the
// validated selection set aside (GroupStatistics::passed_over); empty when no group has one.
std::string passed_over_text(const std::vector<experiment::GroupStatistics>& groups);

// The group tables of every sweep in one, each row led by its sweep's label: for a report of
// several conditions (size x condition x controller).
std::vector<std::string> all_sweeps_table_header();
TableRows all_sweeps_table_rows(const ReportInput& input);

// The paper's three claims (first cell) beside what the sweeps measured (second).
std::vector<std::string> claims_table_header();
TableRows claims_table_rows(const ReportInput& input);

// Training time summed over every evaluated run of every sweep [s].
double total_training_wall_s(const ReportInput& input);

// What the page's figures are, from the runs it reports: "Distances are q_T over 200 control
// steps; success means walking past 15 m without falling. Training time of all runs: 12 s (0.00
// h)." No clause on an episode length or a training time the page has none of. `q_t`: how the
// page writes q_T ("q_T", "q<sub>T</sub>"); `hours`: add the time in hours.
std::string report_scope_sentence(const ReportInput& input, std::string_view q_t, bool hours);

}  // namespace ep::report
