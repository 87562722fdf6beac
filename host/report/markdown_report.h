// The report's tables and figure links as Markdown (`ep report` writes DIR/summary.md beside
// report.html), so that results documents can carry exactly what the command produced.
#pragma once

#include <string>

#include "host/report/html_report.h"
#include "host/report/report_tables.h"

namespace ep::report {

// `figures`: the figures folder as the Markdown file should link it, e.g. "figures".
std::string report_markdown(const ReportInput& input, const std::string& figures);

// A table in Markdown: the header row, the separator, a row per entry.
std::string markdown_table(const std::vector<std::string>& header, const TableRows& rows);

}  // namespace ep::report
