// Command-line parsing for the `ep` subcommands: declared options, positional arguments, and
// one flag per setting of the settings table (--episode.control_steps 100), so that every
// setting is overridable and --help lists them all from the one declaration.
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ep::cli {

struct OptionSpec {
  std::string_view name;        // without the leading "--"
  std::string_view value_name;  // empty for a flag that takes no value
  std::string_view help;
};

struct ParsedCommandLine {
  std::vector<std::string> positional;
  std::map<std::string, std::string, std::less<>> values;     // options with a value
  std::vector<std::string> flags;                             // options without one
  std::vector<std::pair<std::string, std::string>> settings;  // in command-line order
  bool help = false;

  bool has_flag(std::string_view name) const;
  const std::string* value(std::string_view name) const;
};

// Parses `arguments` (after the subcommand name). Throws InputError for an unknown option or a
// missing value, naming `command` so the message can point at its --help.
ParsedCommandLine parse_command_line(std::string_view command,
                                     std::span<const std::string> arguments,
                                     std::span<const OptionSpec> options, bool accepts_settings);

// Help text: the options, then (if accepted) every setting with unit, default and range.
std::string options_help(std::span<const OptionSpec> options, bool accepts_settings);

// Parses a non-negative integer option value; throws InputError naming the option.
unsigned long long parse_unsigned(std::string_view option, std::string_view text);

// Parses a finite decimal number option value; throws InputError naming the option.
double parse_real(std::string_view option, std::string_view text);
// Parses exactly `count` comma-separated integers, e.g. "1,2,3,4,5,6"; throws InputError naming
// the option otherwise.
std::vector<long long> parse_integer_list(std::string_view option, std::string_view text,
                                          std::size_t count);

}  // namespace ep::cli
