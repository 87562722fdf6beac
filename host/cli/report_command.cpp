// `ep report DIR`: DIR/report.html and DIR/figures/ from one sweep folder, or from a folder
// whose subfolders are sweeps (e.g. the A and C sweeps of one protocol), side by side.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "host/cli/commands.h"
#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/design/design_file.h"
#include "host/experiment/sweep_runner.h"
#include "host/render/episode_video.h"
#include "host/report/html_report.h"
#include "host/report/markdown_report.h"
#include "host/report/report_folder.h"
#include "host/sim/robot_model.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    flag_option("no-gif", "Do not render the GIF of the best single-neuron design walking."),
};

constexpr CommandSpec kCommand{
    "report",
    "Usage: ep report DIR [--no-gif]\n\n"
    "Writes DIR/report.html, one self-contained page, and its figures as SVG in\n"
    "DIR/figures/: training curves per network size (the paper's Fig. 3 and 5), the size\n"
    "summary, the best single-neuron design's R and K (Eq. 21), its leg drawing (Fig. 6)\n"
    "and a GIF of it walking; and where DIR has a robustness.json (ep robustness --out),\n"
    "the robustness table and figures. DIR is a sweep folder (ep sweep --out), a folder of\n"
    "sweeps, a folder of such folders (one per condition: sweeps of one experiment are then\n"
    "labelled by their paths and drawn side by side), or a robustness folder.\n",
    kOptions,
    {},
    1,
    "one folder"};

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

// The GIF of the body section's design walking, its bytes; empty, with a warning, when it
// cannot be rendered (the page is still worth having).
std::string walking_gif(const std::filesystem::path& design_path,
                        const std::filesystem::path& gif) {
  const DesignFile design = load_design_file(design_path);
  const RobotModel robot = RobotModel::load(design.model_path, design.config);
  render::ClipOptions clip;
  clip.render.width = 320;
  clip.render.height = 240;
  clip.frames_per_s = 12.5;
  clip.duration_s = 10;
  try {
    render::render_episode_clip(robot, design.config, design.design,
                                experiment::kFirstEvaluationSeed, gif, clip);
    return read_bytes(gif);
  } catch (const InputError& failure) {
    std::fprintf(stderr, "ep report: warning: no GIF of the design walking: %s\n", failure.what());
  }
  return "";
}

}  // namespace

int run_report(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path folder = parsed.positional[0];
  report::ReportFolder contents = report::read_report_folder(folder);
  report::ReportInput& input = contents.input;
  const std::filesystem::path figures = folder / "figures";
  report::write_report_figures(input, figures);
  if (input.body && !parsed.has_flag("no-gif")) {
    input.body->gif =
        walking_gif(*contents.body_design_path, figures / "single_neuron_walking.gif");
  }
  const std::filesystem::path page = folder / "report.html";
  write_file_atomically(page, report::report_html(input));
  write_file_atomically(folder / "summary.md", report::report_markdown(input, "figures"));
  std::printf("wrote %s and summary.md (%zu sweep%s%s; figures in %s)\n", page.string().c_str(),
              input.experiments.size(), input.experiments.size() == 1 ? "" : "s",
              input.robustness ? ", a robustness study" : "", figures.string().c_str());
  return 0;
}

}  // namespace ep::cli
