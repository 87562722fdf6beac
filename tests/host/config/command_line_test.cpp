#include "host/config/command_line.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/common/input_error.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    integer_option("seed", "N", "Seed.", 0, util::kLargestExactInteger, 7),
    integer_option("episodes", "N", "Episodes.", 1, 100, 1),
    real_option("radius", "M", "m", "Radius.", 0.0, 1.0, true, 0.03),
    real_option("force", "N", "N", "Force (default: none).", 0.0, 1e6, true),
    text_option("mode", "A|B", "Mode.", "A"),
    text_option("out", "DIR", "Output."),
    flag_option("json", "JSON."),
};
constexpr CommandSpec kCommand{"try", "Usage: ep try [options]\n", kOptions, kJudgingSettingGroups,
                               0};

ParsedCommandLine parse(std::vector<std::string> arguments) {
  return *parse_command(kCommand, arguments);
}

std::string refusal(std::vector<std::string> arguments) {
  try {
    parse(arguments);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(CommandLine, AccessorsGiveTheDeclaredDefaultWhenAnOptionIsNotGiven) {
  const ParsedCommandLine parsed = parse({});
  EXPECT_EQ(parsed.integer("seed"), 7);
  EXPECT_EQ(parsed.real("radius"), 0.03);
  EXPECT_EQ(parsed.text("mode"), "A");
  EXPECT_FALSE(parsed.given("force"));
  EXPECT_FALSE(parsed.has_flag("json"));
}

TEST(CommandLine, AccessorsGiveTheValueGiven) {
  const ParsedCommandLine parsed =
      parse({"--seed", "12", "--radius=0.5", "--force", "20", "--mode", "B", "--json"});
  EXPECT_EQ(parsed.integer("seed"), 12);
  EXPECT_EQ(parsed.real("radius"), 0.5);
  EXPECT_EQ(parsed.real("force"), 20.0);
  EXPECT_EQ(parsed.text("mode"), "B");
  EXPECT_TRUE(parsed.has_flag("json"));
}

TEST(CommandLine, AValueOutsideTheDeclarationIsRefusedBeforeAnyWork) {
  EXPECT_EQ(refusal({"--episodes", "0"}),
            "option '--episodes' is out of range: 0 is not in [1, 100] (see 'ep try --help')");
  EXPECT_EQ(refusal({"--seed", "99999999999999999999"}),
            "option '--seed' is out of range: 99999999999999999999 is not in [0, 2^53] (see 'ep "
            "try --help')");
  EXPECT_EQ(refusal({"--radius", "0"}),
            "option '--radius' is out of range: 0 is not in (0, 1] m (see 'ep try --help')");
  EXPECT_EQ(refusal({"--radius", "wide"}),
            "option '--radius' expects a number in (0, 1] m, got 'wide' (see 'ep try --help')");
}

TEST(CommandLine, AnOptionFollowedByAnotherOptionHasNoValue) {
  EXPECT_EQ(refusal({"--seed", "--episodes", "2"}),
            "option '--seed' needs a value (see 'ep try --help')");
  // A setting name counts as an option too.
  EXPECT_EQ(refusal({"--out", "--episode.control_steps", "5"}),
            "option '--out' needs a value (see 'ep try --help')");
  // A value that merely starts with dashes but names nothing is a value.
  EXPECT_EQ(parse({"--out", "--not-an-option"}).text("out"), "--not-an-option");
}

TEST(CommandLine, AnOptionWithoutValueOrDefaultIsNamedWhenTheCommandNeedsIt) {
  EXPECT_THROW(
      {
        try {
          (void)parse({}).text("out");
        } catch (const InputError& error) {
          EXPECT_STREQ(error.what(), "ep try needs --out DIR (see 'ep try --help')");
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace ep::cli
