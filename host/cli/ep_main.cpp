// `ep`: the project's one program. Subcommands are listed in kCommands.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "host/cli/commands.h"
#include "host/common/input_error.h"
#include "host/train/mpi_session.h"
#include "shared/util/exit_status.h"

namespace {

constexpr ep::cli::Command kCommands[] = {
    {"train", "Co-design a controller and its body with CMA-ES; write the best design.",
     ep::cli::run_train},
    {"eval", "Evaluate a design file: q_T and every reward term, over one or more seeds.",
     ep::cli::run_eval},
    {"robustness", "Judge a design on robots built differently from the model (variations).",
     ep::cli::run_robustness},
    {"retune", "Re-train a design's controller for the body as it was built (measured).",
     ep::cli::run_retune},
    {"calibration-plan", "Write the stand excitation a built robot plays for ep identify.",
     ep::cli::run_calibration_plan},
    {"identify", "Fit the model to a built robot's stand recordings; write its variations.",
     ep::cli::run_identify},
    {"sweep", "Run the paper's experiment A or C: a resumable grid of training runs.",
     ep::cli::run_sweep},
    {"report", "Write a sweep's plots, tables, leg drawing and gait GIF as one HTML page.",
     ep::cli::run_report},
    {"render", "Draw a design's episode offscreen to MP4, GIF or PNG.", ep::cli::run_render},
    {"body", "Print a design's R and K (paper Eq. 21); draw its leg (Fig. 6).", ep::cli::run_body},
    {"export", "Write a design's fixed-point weights for the robot and its muscle/pulley spec.",
     ep::cli::run_export},
    {"keygen", "Create an Ed25519 key pair for signing weights files.", ep::cli::run_keygen},
    {"inspect", "Check a weights file as the firmware does and print what it holds.",
     ep::cli::run_inspect},
    {"hil", "Run the firmware against the simulated robot on a CAN bus (ep-hil).",
     ep::cli::run_hil},
#ifdef EP_HAVE_DDS
    {"telemetry", "Print or record the firmware's telemetry (DDS) as it runs.",
     ep::cli::run_telemetry},
#endif
};

void print_usage() {
  std::printf(
      "ep: the Embodied Perceptron co-design toolchain\n\n"
      "Usage: ep COMMAND [ARGS...]\n       ep COMMAND --help\n\nCommands:\n");
  for (const ep::cli::Command& command : kCommands) {
    std::printf("  %-16s %s\n", std::string(command.name).c_str(),
                std::string(command.summary).c_str());
  }
  std::printf(
      "\nExit status: 0 done, 2 bad input (the message names the problem; nothing was done), 3 "
      "stopped early (ep telemetry: a timeout before --count),\n130 stopped by Ctrl-C (the same "
      "command continues), 70 internal error; ep hil: 1 the scenario failed.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun, MPI lives for the whole program (ep train spreads generations over ranks).
  ep::train::MpiSession mpi(&argc, &argv);
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h" ||
      arguments[0] == "help") {
    // ep help COMMAND: that command's help.
    if (arguments.size() >= 2 && arguments[0] == "help") {
      for (const ep::cli::Command& command : kCommands) {
        if (arguments[1] == command.name) {
          const std::vector<std::string> help = {"--help"};
          return command.run(help);
        }
      }
      std::fprintf(stderr, "ep: error: unknown command '%s' (see 'ep --help')\n",
                   arguments[1].c_str());
      return ep::util::kExitBadInput;
    }
    print_usage();
    return arguments.empty() ? ep::util::kExitBadInput : ep::util::kExitDone;
  }
  try {
    for (const ep::cli::Command& command : kCommands) {
      if (arguments[0] == command.name) {
        return command.run(std::span(arguments).subspan(1));
      }
    }
    throw ep::InputError("unknown command '" + arguments[0] + "' (see 'ep --help')");
  } catch (const ep::InputError& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "ep: error: %s\n", error.what());
    return ep::util::kExitBadInput;
  } catch (const std::exception& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "ep: internal error: %s\n", error.what());
    return ep::util::kExitInternalError;
  }
}
