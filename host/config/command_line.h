// Command-line parsing for the `ep` subcommands: declared options, positional arguments, and
// one flag per setting of the settings table (--episode.control_steps 100), so that every
// setting is overridable and --help lists them all from the one declaration.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "shared/util/option_spec.h"

namespace ep::cli {

// Options are declared with shared/util/option_spec.h's table entries: each states its kind,
// unit, default and range once, and parsing, the accessors below and --help all read it.
using util::flag_option;
using util::integer_option;
using util::OptionSpec;
using util::real_option;
using util::text_option;
using util::with_unit;

// The settings a command takes, by the group their key starts with (episode.control_steps is in
// "episode"): only those that act on what the command runs. A setting of another group is
// refused, naming the command; --help lists the command's groups alone.
// Judging a design: its controller, its observation and how it was trained are the design's.
inline constexpr std::string_view kJudgingSettingGroups[] = {"episode", "reward", "actuator"};
// Training the controller of a given design again (ep retune): its shape and start are given.
inline constexpr std::string_view kRetrainingSettingGroups[] = {"episode", "reward", "actuator",
                                                                "train"};
// Sweeping network sizes (ep sweep): the controller is set per run.
inline constexpr std::string_view kSweepSettingGroups[] = {"episode",     "reward", "actuator",
                                                           "observation", "search", "train"};
// Training from nothing (ep train): every setting acts.
inline constexpr std::string_view kTrainingSettingGroups[] = {
    "episode", "reward", "actuator", "observation", "controller", "search", "train"};

// What a subcommand accepts and what its --help prints.
struct CommandSpec {
  std::string_view name;   // "eval": messages name "ep eval" and point at 'ep eval --help'
  std::string_view usage;  // the usage lines and description; --help follows it with options
  std::span<const OptionSpec> options;
  // The setting groups it takes (--SETTING VALUE for each setting in them); none: no settings.
  std::span<const std::string_view> setting_groups = {};
  int positional_count = 0;               // exactly this many positional arguments
  std::string_view positional_what = "";  // for the error, e.g. "one design file"
};

struct ParsedCommandLine {
  std::string command;                  // the subcommand's name
  std::span<const OptionSpec> options;  // what the command declares
  std::vector<std::string> positional;
  std::map<std::string, std::string, std::less<>> values;     // options with a value
  std::vector<std::string> flags;                             // options without one
  std::vector<std::pair<std::string, std::string>> settings;  // in command-line order

  bool has_flag(std::string_view name) const;
  const std::string* value(std::string_view name) const;
  // The value of an option the command cannot do without; throws InputError naming it as
  // "--name value_name" when it is missing.
  const std::string& required(std::string_view name, std::string_view value_name) const;

  // An integer or real option's value, checked against its declaration when parsed, or its
  // declared default. Throws InputError when it has neither (the command needs it).
  long long integer(std::string_view name) const;
  double real(std::string_view name) const;
  // A text option's value, else its declared default; throws InputError when it has neither.
  std::string text(std::string_view name) const;
  bool given(std::string_view name) const { return value(name) != nullptr; }

 private:
  const OptionSpec& spec(std::string_view name) const;
  double number(std::string_view name) const;
};

// Parses a subcommand's `arguments` (after its name). With -h or --help prints the usage and
// the options (and settings, if accepted) and returns nothing: the command is done. Throws
// InputError, naming the command and pointing at its --help, for an unknown option, a missing
// value or a wrong number of positional arguments.
std::optional<ParsedCommandLine> parse_command(const CommandSpec& command,
                                               std::span<const std::string> arguments);

// Parses one finite decimal number of a list-valued option (e.g. "--leg-mass-kg L,R"); throws
// InputError naming the option.
double parse_real(std::string_view option, std::string_view text);
// Parses exactly `count` comma-separated integers, e.g. "1,2,3,4,5,6", or one or more when
// `count` is empty; throws InputError naming the option otherwise.
std::vector<long long> parse_integer_list(std::string_view option, std::string_view text,
                                          std::optional<std::size_t> count);

}  // namespace ep::cli
