// The run configuration a command line describes: the defaults, then --config FILE.toml, then
// options that are short names for settings (--hidden for controller.hidden), then every
// --SETTING VALUE flag in command-line order; validated as a whole.
#pragma once

#include <span>
#include <string_view>

#include "host/config/command_line.h"
#include "host/config/run_config.h"

namespace ep::cli {

// Options several commands take, declared once.
inline constexpr OptionSpec kThreadsOption = integer_option(
    "threads", "N", "Worker threads for the command's walks; 0 uses every core.", 0, 1024, 0);
// Read by judging_config below; checked as the setting episode.physics_step_s.
inline constexpr OptionSpec kJudgingStepOption = with_unit(
    text_option("physics-step", "DT",
                "MuJoCo time step of the command's walks (default: the design's own step / 5, "
                "the step designs are judged at; checked as the setting "
                "episode.physics_step_s)."),
    "s");

struct SettingAlias {
  std::string_view option;   // e.g. "hidden"
  std::string_view setting;  // e.g. "controller.hidden"
};

// train.variations and train.initial_design come out as "none" or an absolute path: "default"
// is the shipped variations file, and a relative path is taken relative to the config file that
// named it (else the working folder).
// Throws InputError for an unreadable config file or a bad value, naming where it came from.
RunConfig run_config_from_options(const ParsedCommandLine& parsed,
                                  std::span<const SettingAlias> aliases);

// `config` at the step its walks are judged at: --physics-step when given, else its own
// judging step (judging_step_config in host/config/run_config.h).
RunConfig judging_config(const RunConfig& config, const ParsedCommandLine& parsed);

}  // namespace ep::cli
