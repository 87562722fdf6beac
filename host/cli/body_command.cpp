// `ep body DESIGN.json`: the paper's Experiment B for one design: its R and K printed like
// Eq. (21), and with --svg the leg drawing of Fig. 6.
#include <cstdio>

#include "host/cli/commands.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/design/design_file.h"
#include "host/report/body_matrices.h"
#include "host/report/leg_drawing.h"
#include "host/sim/leg_geometry.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("svg", "FILE.svg",
                "Also draw the leg with its muscles, colored by stiffness (Fig. 6)."),
    flag_option("latex", "Print R and K as LaTeX instead of a table."),
};

constexpr CommandSpec kCommand{
    "body",
    "Usage: ep body DESIGN.json [--svg FILE.svg] [--latex]\n\n"
    "Prints an embodied design's body: the moment-arm matrix R (10 muscles x hip, knee,\n"
    "ankle [m]) and K = diag(k), as the paper's Eq. (21), with each muscle's b.\n",
    kOptions,
    {},
    1,
    "one design file"};

}  // namespace

int run_body(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  if (parsed.given("svg")) require_output_file("--svg", parsed.text("svg"));
  const DesignFile file = load_design_file(parsed.positional[0]);
  if (!file.design.body) {
    throw InputError("'" + file.path.string() + "' is a " +
                     std::string(controller_kind_name(file.design.kind)) +
                     " design: it has no body to print");
  }
  const body::BodyDesign<double>& design = *file.design.body;
  if (parsed.has_flag("latex")) {
    std::printf("%s", report::body_matrices_latex(design).c_str());
  } else {
    std::printf("%s%s%s\n", file.path.string().c_str(), file.name.empty() ? "" : ": ",
                file.name.c_str());
    std::printf("%s", report::body_matrices_text(design).c_str());
    int unbuildable = 0;
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      unbuildable += !body::muscle_buildable(design, muscle);
    }
    if (unbuildable > 0) {
      std::printf("%d muscle%s cannot be built (a moment arm or stiffness <= 0)\n", unbuildable,
                  unbuildable == 1 ? "" : "s");
    }
  }
  if (const std::string* svg = parsed.value("svg")) {
    const RobotModel robot = RobotModel::load(file.model_path, file.config);
    const std::string title = file.name.empty() ? "Trained body" : file.name;
    write_file_atomically(*svg, report::leg_drawing_svg(leg_geometry(robot, 0), design, title));
    if (!parsed.has_flag("latex")) std::printf("drawing: %s\n", svg->c_str());
  }
  return 0;
}

}  // namespace ep::cli
