#include "host/config/command_line.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "host/common/input_error.h"
#include "host/common/list_text.h"
#include "host/config/settings.h"

namespace ep::cli {
namespace {

// The group of a setting's key: "episode" of "episode.control_steps".
std::string_view setting_group(std::string_view key) { return key.substr(0, key.find('.')); }

bool in_groups(std::span<const std::string_view> groups, std::string_view key) {
  return std::find(groups.begin(), groups.end(), setting_group(key)) != groups.end();
}

// "episode, reward and actuator".
std::string groups_text(std::span<const std::string_view> groups) {
  const std::vector<std::string> names(groups.begin(), groups.end());
  return list_text(names);
}

bool is_setting(std::string_view name) {
  const auto infos = setting_infos();
  return std::any_of(infos.begin(), infos.end(),
                     [name](const SettingInfo& info) { return info.key == name; });
}

ParsedCommandLine parse_command_line(std::string_view command,
                                     std::span<const std::string> arguments,
                                     std::span<const OptionSpec> options,
                                     std::span<const std::string_view> setting_groups, bool& help);
std::string options_help(std::span<const OptionSpec> options,
                         std::span<const std::string_view> setting_groups);

std::string see_help(std::string_view command) {
  return " (see 'ep " + std::string(command) + " --help')";
}

}  // namespace

bool ParsedCommandLine::has_flag(std::string_view name) const {
  return std::find(flags.begin(), flags.end(), name) != flags.end();
}

const OptionSpec& ParsedCommandLine::spec(std::string_view name) const {
  const auto found = std::find_if(options.begin(), options.end(),
                                  [name](const OptionSpec& option) { return option.name == name; });
  if (found == options.end()) {
    throw std::logic_error("ep " + command + " reads --" + std::string(name) +
                           ", which it does not declare");
  }
  return *found;
}

double ParsedCommandLine::number(std::string_view name) const {
  const OptionSpec& option = spec(name);
  if (option.kind != util::OptionKind::integer && option.kind != util::OptionKind::real) {
    throw std::logic_error("--" + std::string(name) + " is not declared as a number");
  }
  if (const std::string* text = value(name)) {
    // Checked against the declaration when parsed.
    return util::parse_option_value(option, *text).number;
  }
  if (!option.has_default) {
    throw InputError("ep " + command + " needs --" + std::string(name) + " " +
                     std::string(option.value_name) + see_help(command));
  }
  return option.default_number;
}

long long ParsedCommandLine::integer(std::string_view name) const {
  return (long long)number(name);
}

double ParsedCommandLine::real(std::string_view name) const { return number(name); }

std::string ParsedCommandLine::text(std::string_view name) const {
  const OptionSpec& option = spec(name);
  if (const std::string* given = value(name)) return *given;
  if (!option.has_default) return required(name, option.value_name);
  return std::string(option.default_text);
}

const std::string* ParsedCommandLine::value(std::string_view name) const {
  const auto found = values.find(name);
  return found == values.end() ? nullptr : &found->second;
}

const std::string& ParsedCommandLine::required(std::string_view name,
                                               std::string_view value_name) const {
  const std::string* found = value(name);
  if (!found) {
    throw InputError("ep " + command + " needs --" + std::string(name) + " " +
                     std::string(value_name) + see_help(command));
  }
  return *found;
}

std::optional<ParsedCommandLine> parse_command(const CommandSpec& command,
                                               std::span<const std::string> arguments) {
  bool help = false;
  ParsedCommandLine parsed =
      parse_command_line(command.name, arguments, command.options, command.setting_groups, help);
  if (help) {
    std::fputs(std::string(command.usage).c_str(), stdout);
    std::fputs("\n", stdout);
    std::fputs(options_help(command.options, command.setting_groups).c_str(), stdout);
    return std::nullopt;
  }
  const int count = int(parsed.positional.size());
  if (count != command.positional_count) {
    if (command.positional_count == 0) {
      throw InputError("ep " + parsed.command + " takes no positional arguments, got '" +
                       parsed.positional[0] + "'" + see_help(command.name));
    }
    throw InputError("ep " + parsed.command + " takes exactly " +
                     std::string(command.positional_what) + ", got " + std::to_string(count) +
                     see_help(command.name));
  }
  return parsed;
}

namespace {

ParsedCommandLine parse_command_line(std::string_view command,
                                     std::span<const std::string> arguments,
                                     std::span<const OptionSpec> options,
                                     std::span<const std::string_view> setting_groups, bool& help) {
  ParsedCommandLine parsed;
  parsed.command = std::string(command);
  parsed.options = options;
  const std::string see_help = cli::see_help(command);
  for (std::size_t index = 0; index < arguments.size(); ++index) {
    const std::string& argument = arguments[index];
    if (argument == "-h" || argument == "--help") {
      help = true;
      continue;
    }
    if (argument.size() < 3 || argument.compare(0, 2, "--") != 0) {
      parsed.positional.push_back(argument);
      continue;
    }
    std::string name = argument.substr(2);
    std::string inline_value;
    bool has_inline_value = false;
    if (const std::size_t equals = name.find('='); equals != std::string::npos) {
      inline_value = name.substr(equals + 1);
      name.resize(equals);
      has_inline_value = true;
    }
    auto find_option = [&](std::string_view option_name) {
      return std::find_if(options.begin(), options.end(),
                          [&](const OptionSpec& option) { return option.name == option_name; });
    };
    // The next argument, unless there is none or it is another of the command's options
    // ("--seed --episodes 2": --seed has no value).
    auto take_value = [&]() -> std::string {
      if (has_inline_value) return inline_value;
      const bool next_is_option =
          index + 1 < arguments.size() && arguments[index + 1].starts_with("--") &&
          (find_option(std::string_view(arguments[index + 1]).substr(2)) != options.end() ||
           is_setting(std::string_view(arguments[index + 1]).substr(2)));
      if (index + 1 >= arguments.size() || next_is_option) {
        throw InputError("option '--" + name + "' needs a value" + see_help);
      }
      return arguments[++index];
    };
    const auto spec = find_option(name);
    if (spec != options.end()) {
      if (spec->kind == util::OptionKind::flag) {
        if (has_inline_value) throw InputError("option '--" + name + "' takes no value");
        parsed.flags.push_back(name);
      } else {
        std::string text = take_value();
        const util::OptionValue checked = util::parse_option_value(*spec, text);
        if (checked.problem != util::OptionProblem::none) {
          std::string message;
          util::write_option_problem([&](std::string_view piece) { message += piece; }, *spec,
                                     checked.problem, text);
          throw InputError(message + see_help);
        }
        parsed.values[name] = std::move(text);
      }
    } else if (is_setting(name)) {
      if (!in_groups(setting_groups, name)) {
        throw InputError("setting '--" + name + "' does not act on ep " + std::string(command) +
                         (setting_groups.empty()
                              ? " (it takes no settings)"
                              : " (it takes the " + groups_text(setting_groups) + " settings)") +
                         see_help);
      }
      parsed.settings.emplace_back(name, take_value());
    } else {
      throw InputError("unknown option '--" + name + "'" + see_help);
    }
  }
  return parsed;
}

std::string options_help(std::span<const OptionSpec> options,
                         std::span<const std::string_view> setting_groups) {
  std::string out = "Options:\n";
  for (const OptionSpec& option : options) {
    util::write_option_help([&out](std::string_view piece) { out += piece; }, option);
  }
  out += "  -h, --help\n      Show this help.\n";
  if (setting_groups.empty()) return out;
  out += "\n";
  util::write_wrapped([&out](std::string_view piece) { out += piece; },
                      "Settings (" + groups_text(setting_groups) +
                          "; they override the design's or the config file's; per-joint settings "
                          "take one number or a list of 6 in the order hip_l knee_l ankle_l hip_r "
                          "knee_r ankle_r, e.g. \"[1,2,3,4,5,6]\"):",
                      0, 96);
  for (const SettingInfo& info : setting_infos()) {
    if (!in_groups(setting_groups, info.key)) continue;
    out += "  --" + std::string(info.key) + " VALUE";
    if (!info.unit.empty()) out += "  [" + std::string(info.unit) + "]";
    out += "  default " + info.default_text + ", range " + info.range_text + "\n";
    util::write_wrapped([&out](std::string_view piece) { out += piece; }, info.description, 6, 96);
  }
  return out;
}

}  // namespace

double parse_real(std::string_view option, std::string_view text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw InputError("option '--" + std::string(option) + "' expects a number, got '" +
                     std::string(text) + "'");
  }
  return value;
}

std::vector<long long> parse_integer_list(std::string_view option, std::string_view text,
                                          std::optional<std::size_t> count) {
  std::vector<long long> values;
  bool valid = true;
  std::size_t start = 0;
  while (valid) {
    const std::size_t comma = text.find(',', start);
    const std::string_view piece =
        text.substr(start, comma == std::string_view::npos ? text.size() - start : comma - start);
    long long value = 0;
    const auto [end, error] = std::from_chars(piece.data(), piece.data() + piece.size(), value);
    valid = !piece.empty() && error == std::errc() && end == piece.data() + piece.size();
    values.push_back(value);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (!valid || (count && values.size() != *count)) {
    const std::string how_many = count ? std::to_string(*count) + " " : "";
    throw InputError("option '--" + std::string(option) + "' expects " + how_many +
                     "comma-separated integers, got '" + std::string(text) + "'");
  }
  return values;
}

}  // namespace ep::cli
