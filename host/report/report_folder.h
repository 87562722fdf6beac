// What `ep report FOLDER` puts on its page, read from the folder: the sweeps in it or in its
// subfolders (experiments A and C, conditions side by side), the body of the best single-neuron
// design (experiment B), and a robustness study (ep robustness --out); and the page's figures,
// written beside it. Rendering the design's walk is the caller's (host/render sits above).
#pragma once

#include <filesystem>
#include <optional>

#include "host/report/html_report.h"

namespace ep::report {

struct ReportFolder {
  ReportInput input;  // everything but the body section's GIF
  // The design file of the body section, for a clip of it walking; none without a body section.
  std::optional<std::filesystem::path> body_design_path;
};

// Throws InputError when `folder` is not a folder or holds neither a sweep (sweep.json in it, in
// its subfolders or theirs) nor robustness.json, and for a sweep or study it cannot read.
ReportFolder read_report_folder(const std::filesystem::path& folder);

// The figures of `input` into `figures` (created if missing): each section's training curves,
// the size summaries, the single-neuron leg and each robustness sweep, as SVG files named as
// the pages link them.
void write_report_figures(const ReportInput& input, const std::filesystem::path& figures);

}  // namespace ep::report
