// The subcommands of `ep`. Each takes the arguments after its name, prints to stdout, returns
// the process exit code (0 done, 2 bad input) and throws InputError for bad input.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace ep::cli {

struct Command {
  std::string_view name;
  std::string_view summary;
  int (*run)(std::span<const std::string> arguments);
};

int run_eval(std::span<const std::string> arguments);
int run_train(std::span<const std::string> arguments);
int run_sweep(std::span<const std::string> arguments);
int run_report(std::span<const std::string> arguments);
int run_render(std::span<const std::string> arguments);
int run_body(std::span<const std::string> arguments);
int run_export(std::span<const std::string> arguments);
int run_keygen(std::span<const std::string> arguments);
int run_inspect(std::span<const std::string> arguments);
int run_telemetry(std::span<const std::string> arguments);
int run_hil(std::span<const std::string> arguments);
int run_robustness(std::span<const std::string> arguments);
int run_retune(std::span<const std::string> arguments);
int run_calibration_plan(std::span<const std::string> arguments);
int run_identify(std::span<const std::string> arguments);

}  // namespace ep::cli
