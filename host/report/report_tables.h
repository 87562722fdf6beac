// The tables of a sweep report as plain text cells, one definition for both renderings: the
// HTML page (html_report.h) and the Markdown summary (markdown_report.h).
#pragma once

#include <string>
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

}  // namespace ep::report
