#include "shared/util/option_spec.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace ep::util {
namespace {

std::string help_of(const OptionSpec& spec) {
  std::string text;
  write_option_help([&text](std::string_view piece) { text += piece; }, spec);
  return text;
}

std::string problem_of(const OptionSpec& spec, std::string_view value) {
  const OptionValue parsed = parse_option_value(spec, value);
  std::string text;
  write_option_problem([&text](std::string_view piece) { text += piece; }, spec, parsed.problem,
                       value);
  return text;
}

constexpr OptionSpec kThreads = integer_option("threads", "N", "Worker threads.", 0, 1024, 0);
constexpr OptionSpec kRadius =
    real_option("max-pulley-radius", "M", "m", "Largest pulley radius.", 0.0, 1.0, true, 0.03);

TEST(OptionSpec, HelpPrintsTheDeclaredUnitDefaultAndRange) {
  EXPECT_EQ(help_of(kRadius),
            "  --max-pulley-radius M  [m]  default 0.03, range (0, 1]\n"
            "      Largest pulley radius.\n");
  EXPECT_EQ(help_of(kThreads),
            "  --threads N  default 0, range [0, 1024]\n      Worker threads.\n");
  EXPECT_EQ(help_of(text_option("can", "IFACE", "The interface.", "vcan0")),
            "  --can IFACE  default vcan0\n      The interface.\n");
  EXPECT_EQ(help_of(flag_option("json", "Print JSON.")), "  --json\n      Print JSON.\n");
}

TEST(OptionSpec, ValuesInsideTheRangeParseAndTheEndsFollowTheDeclaration) {
  EXPECT_EQ(parse_option_value(kThreads, "0").problem, OptionProblem::none);
  EXPECT_EQ(parse_option_value(kThreads, "1024").number, 1024.0);
  EXPECT_EQ(parse_option_value(kThreads, "1025").problem, OptionProblem::out_of_range);
  EXPECT_EQ(parse_option_value(kRadius, "1").problem, OptionProblem::none);
  // The open end: 0 is refused, the smallest positive number is not.
  EXPECT_EQ(parse_option_value(kRadius, "0").problem, OptionProblem::out_of_range);
  EXPECT_EQ(parse_option_value(kRadius, "1e-300").problem, OptionProblem::none);
}

TEST(OptionSpec, MalformedValuesAreNamedForWhatIsWrong) {
  EXPECT_EQ(parse_option_value(kThreads, "2.5").problem, OptionProblem::not_an_integer);
  EXPECT_EQ(parse_option_value(kThreads, "").problem, OptionProblem::not_an_integer);
  EXPECT_EQ(parse_option_value(kThreads, "99999999999999999999").problem,
            OptionProblem::out_of_range);
  EXPECT_EQ(parse_option_value(kRadius, "nan").problem, OptionProblem::not_a_number);
  EXPECT_EQ(parse_option_value(kRadius, "inf").problem, OptionProblem::not_a_number);
  EXPECT_EQ(parse_option_value(kRadius, "0.1m").problem, OptionProblem::not_a_number);
  EXPECT_EQ(parse_option_value(kRadius, "1e999").problem, OptionProblem::out_of_range);
  EXPECT_EQ(problem_of(kThreads, "x"),
            "option '--threads' expects an integer in [0, 1024], got 'x'");
  EXPECT_EQ(problem_of(kThreads, "99999999999999999999"),
            "option '--threads' is out of range: 99999999999999999999 is not in [0, 1024]");
  EXPECT_EQ(problem_of(kRadius, "0"),
            "option '--max-pulley-radius' is out of range: 0 is not in (0, 1] m");
}

TEST(OptionSpec, RandomIntegersAreAcceptedExactlyWhenTheyLieInTheRange) {
  std::mt19937_64 random(20261222);
  std::uniform_int_distribution<long long> draw(-5000, 5000);
  for (int trial = 0; trial < 2000; ++trial) {
    const long long low = draw(random);
    const long long high = low + std::abs(draw(random));
    const OptionSpec spec = integer_option("n", "N", "", double(low), double(high));
    const long long value = draw(random);
    const OptionValue parsed = parse_option_value(spec, std::to_string(value));
    const bool inside = value >= low && value <= high;
    EXPECT_EQ(parsed.problem == OptionProblem::none, inside)
        << value << " in " << low << ".." << high;
    if (inside) {
      EXPECT_EQ(parsed.number, double(value));
    }
  }
}

TEST(OptionSpec, WrappedHelpNeverPassesTheWidthUnlessAWordIsLongerThanIt) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> length(1, 20);
  for (int trial = 0; trial < 200; ++trial) {
    std::string text;
    for (int word = 0; word < 40; ++word) {
      if (!text.empty()) text += ' ';
      text += std::string(std::size_t(length(random)), 'a' + char(word % 26));
    }
    std::string out;
    write_wrapped([&out](std::string_view piece) { out += piece; }, text, 6, 40);
    std::size_t start = 0;
    std::string joined;
    while (start < out.size()) {
      const std::size_t end = out.find('\n', start);
      const std::string line = out.substr(start, end - start);
      EXPECT_LE(line.size(), 40u) << line;
      EXPECT_EQ(line.substr(0, 6), "      ");
      joined += (joined.empty() ? "" : " ") + line.substr(6);
      start = end + 1;
    }
    EXPECT_EQ(joined, text);
  }
}

}  // namespace
}  // namespace ep::util
