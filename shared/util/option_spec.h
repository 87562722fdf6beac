// A command-line option declared once: its name, what its value is (a flag, a word or path, an
// integer or a real number), its unit, default and range. The programs' parsers check values
// against the declaration and their --help prints it, so a default or a bound cannot be stated
// twice (ep's subcommands, ep-hil and ep-firmware all use this header).
//
// No heap, no exceptions: parsing returns a result the caller turns into its own error, and
// help text goes to a sink the caller provides (any callable taking std::string_view).
#pragma once

#include <charconv>
#include <cstdint>
#include <limits>
#include <string_view>
#include <system_error>

namespace ep::util {

enum class OptionKind : std::uint8_t { flag, text, integer, real };

struct OptionSpec {
  std::string_view name;        // without the leading "--"
  std::string_view value_name;  // "N", "FILE.toml"; empty for a flag
  std::string_view help;
  OptionKind kind = OptionKind::text;
  std::string_view unit = "";  // SI unit of an integer or real value; "" when dimensionless
  bool has_default = false;
  // The default of an integer or real option; a text option's is default_text.
  double default_number = 0.0;
  std::string_view default_text = "";
  // The accepted range of an integer or real option, both ends included unless least_open.
  double least = 0.0;
  double most = 0.0;
  bool least_open = false;
};

// Declarations, so that a table reads as a list of what each option is.
constexpr OptionSpec flag_option(std::string_view name, std::string_view help) {
  return {name, "", help, OptionKind::flag};
}
constexpr OptionSpec text_option(std::string_view name, std::string_view value_name,
                                 std::string_view help, std::string_view default_text = "") {
  OptionSpec spec{name, value_name, help, OptionKind::text};
  spec.has_default = !default_text.empty();
  spec.default_text = default_text;
  return spec;
}
// An integer from `least` to `most`; integers are held as doubles, exact up to 2^53.
constexpr OptionSpec integer_option(std::string_view name, std::string_view value_name,
                                    std::string_view help, double least, double most) {
  OptionSpec spec{name, value_name, help, OptionKind::integer};
  spec.least = least;
  spec.most = most;
  return spec;
}
constexpr OptionSpec integer_option(std::string_view name, std::string_view value_name,
                                    std::string_view help, double least, double most,
                                    double default_value) {
  OptionSpec spec = integer_option(name, value_name, help, least, most);
  spec.has_default = true;
  spec.default_number = default_value;
  return spec;
}
constexpr OptionSpec real_option(std::string_view name, std::string_view value_name,
                                 std::string_view unit, std::string_view help, double least,
                                 double most, bool least_open = false) {
  OptionSpec spec{name, value_name, help, OptionKind::real, unit};
  spec.least = least;
  spec.most = most;
  spec.least_open = least_open;
  return spec;
}
constexpr OptionSpec real_option(std::string_view name, std::string_view value_name,
                                 std::string_view unit, std::string_view help, double least,
                                 double most, bool least_open, double default_value) {
  OptionSpec spec = real_option(name, value_name, unit, help, least, most, least_open);
  spec.has_default = true;
  spec.default_number = default_value;
  return spec;
}

// `spec` with a unit (an integer, or a text option whose value is checked elsewhere).
constexpr OptionSpec with_unit(OptionSpec spec, std::string_view unit) {
  spec.unit = unit;
  return spec;
}

// The largest integer an integer option can hold exactly.
inline constexpr double kLargestExactInteger = 9007199254740992.0;  // 2^53

enum class OptionProblem : std::uint8_t { none, not_a_number, not_an_integer, out_of_range };

struct OptionValue {
  OptionProblem problem = OptionProblem::none;
  double number = 0.0;  // an integer or real option's value
};

// Reads `text` as the value of `spec` (integer or real); any other kind reads as valid.
inline OptionValue parse_option_value(const OptionSpec& spec, std::string_view text) {
  OptionValue value;
  if (spec.kind != OptionKind::integer && spec.kind != OptionKind::real) return value;
  const char* const first = text.data();
  const char* const last = text.data() + text.size();
  if (spec.kind == OptionKind::integer) {
    long long integer = 0;
    const auto [end, error] = std::from_chars(first, last, integer);
    if (error == std::errc::result_out_of_range && end == last) {
      value.problem = OptionProblem::out_of_range;
      return value;
    }
    if (error != std::errc() || end != last) {
      value.problem = OptionProblem::not_an_integer;
      return value;
    }
    value.number = double(integer);
  } else {
    double real = 0.0;
    const auto [end, error] = std::from_chars(first, last, real);
    const bool finite = real == real && real <= std::numeric_limits<double>::max() &&
                        real >= -std::numeric_limits<double>::max();
    if (error == std::errc::result_out_of_range && end == last) {
      value.problem = OptionProblem::out_of_range;
      return value;
    }
    if (error != std::errc() || end != last || !finite) {
      value.problem = OptionProblem::not_a_number;
      return value;
    }
    value.number = real;
  }
  const bool above_least = spec.least_open ? value.number > spec.least : value.number >= spec.least;
  if (!above_least || value.number > spec.most) value.problem = OptionProblem::out_of_range;
  return value;
}

namespace option_detail {

template <typename Sink>
void write_number(Sink& sink, double number, OptionKind kind) {
  char buffer[32];
  // Whole numbers as integers ("1000000", not "1e+06"); others as the shortest round trip.
  const bool whole = kind == OptionKind::integer ||
                     (number == double((long long)number) && number < 1e15 && number > -1e15);
  const auto result = whole ? std::to_chars(buffer, buffer + sizeof buffer, (long long)number)
                            : std::to_chars(buffer, buffer + sizeof buffer, number);
  sink(std::string_view(buffer, std::size_t(result.ptr - buffer)));
}

// "[0, 1024]", "(0, 1]".
template <typename Sink>
void write_range(Sink& sink, const OptionSpec& spec) {
  sink(spec.least_open ? "(" : "[");
  write_number(sink, spec.least, spec.kind);
  sink(", ");
  if (spec.most >= kLargestExactInteger && spec.kind == OptionKind::integer) {
    sink("2^53");
  } else {
    write_number(sink, spec.most, spec.kind);
  }
  sink("]");
}

}  // namespace option_detail

// `text` as --help prints a description: at `indent` columns, wrapped at `width`.
template <typename Sink>
void write_wrapped(Sink&& sink, std::string_view text, std::size_t indent, std::size_t width) {
  constexpr std::string_view kSpaces = "                ";
  const std::string_view margin =
      kSpaces.substr(0, indent < kSpaces.size() ? indent : kSpaces.size());
  std::size_t column = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view word = text.substr(start, end - start);
    if (column == 0) {
      sink(margin);
      column = margin.size();
    } else if (column + 1 + word.size() > width) {
      sink("\n");
      sink(margin);
      column = margin.size();
    } else {
      sink(" ");
      ++column;
    }
    sink(word);
    column += word.size();
    start = end + 1;
  }
  sink("\n");
}

// "default 0.03, range (0, 1]" (nothing for a flag or text option without a default).
template <typename Sink>
void write_option_default_and_range(Sink&& sink, const OptionSpec& spec) {
  const bool numeric = spec.kind == OptionKind::integer || spec.kind == OptionKind::real;
  if (spec.has_default) {
    sink("default ");
    if (numeric) {
      option_detail::write_number(sink, spec.default_number, spec.kind);
    } else {
      sink(spec.default_text);
    }
  }
  if (!numeric) return;
  if (spec.has_default) sink(", ");
  sink("range ");
  option_detail::write_range(sink, spec);
}

// One option as --help prints it:
//   --max-pulley-radius M  [m]  default 0.03, range (0, 1]
//       Largest pulley radius: ...
template <typename Sink>
void write_option_help(Sink&& sink, const OptionSpec& spec) {
  sink("  --");
  sink(spec.name);
  if (!spec.value_name.empty()) {
    sink(" ");
    sink(spec.value_name);
  }
  if (!spec.unit.empty()) {
    sink("  [");
    sink(spec.unit);
    sink("]");
  }
  const bool numeric = spec.kind == OptionKind::integer || spec.kind == OptionKind::real;
  if (spec.has_default || numeric) {
    sink("  ");
    write_option_default_and_range(sink, spec);
  }
  sink("\n");
  write_wrapped(sink, spec.help, 6, 96);
}

// What is wrong with `text` as the value of `spec`, e.g. "option '--threads' expects an
// integer from 0 to 1024, got 'x'".
template <typename Sink>
void write_option_problem(Sink&& sink, const OptionSpec& spec, OptionProblem problem,
                          std::string_view text) {
  sink("option '--");
  sink(spec.name);
  sink("' ");
  if (problem == OptionProblem::out_of_range) {
    sink("is out of range: ");
    sink(text);
    sink(" is not in ");
  } else {
    sink(problem == OptionProblem::not_an_integer ? "expects an integer in "
                                                  : "expects a number in ");
  }
  option_detail::write_range(sink, spec);
  if (!spec.unit.empty()) {
    sink(" ");
    sink(spec.unit);
  }
  if (problem != OptionProblem::out_of_range) {
    sink(", got '");
    sink(text);
    sink("'");
  }
}

}  // namespace ep::util
