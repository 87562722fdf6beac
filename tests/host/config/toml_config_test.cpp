// TOML config files (host/config/toml_config.h) read into the settings, including the shipped
// paper configuration.
#include "host/config/toml_config.h"

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

TEST(TomlConfig, ShippedPaperConfigRestoresThePapersReward) {
  RunConfig config = default_run_config();
  EXPECT_GT(config.reward.torque_weight, 0.0);  // the default adds the thermal term
  apply_config_json(
      config,
      read_toml_config(test::source_dir() / "models" / "configs" / "paper_reward.toml",
                       "config file"),
      "paper_reward.toml");
  EXPECT_EQ(config.reward.torque_weight, 0.0);
  EXPECT_EQ(config.search.active_force_weight_n, 200.0);
  EXPECT_EQ(config.search.active_force_bias_n, 50.0);
  EXPECT_EQ(config.train.episodes_per_candidate, 1);
}

TEST(TomlConfig, TablesArraysAndScalarsBecomeSettings) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("run.toml",
                                    "[episode]\ncontrol_steps = 77\nmuscles = \"emulated\"\n"
                                    "initial_angle_max_rad = [0.1, 0.1, 0.1, 0.2, 0.2, 0.2]\n"
                                    "[controller]\nhidden = [4, 4]\n[reward]\nalpha = 0.5\n");
  RunConfig config = default_run_config();
  apply_config_json(config, read_toml_config(path, "config file"), "run.toml");
  EXPECT_EQ(config.episode.control_steps, 77);
  EXPECT_EQ(config.episode.muscles, MuscleRealization::emulated);
  EXPECT_EQ(config.episode.initial_angle_max_rad[4], 0.2);
  EXPECT_EQ(config.controller.hidden_sizes, (std::vector<int>{4, 4}));
  EXPECT_EQ(config.reward.alpha, 0.5);
}

TEST(TomlConfig, SyntaxErrorNamesFileAndLine) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("broken.toml", "[reward]\nalpha = = 3\n");
  try {
    read_toml_config(path, "config file");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("broken.toml"), std::string::npos) << message;
    EXPECT_NE(message.find("line 2"), std::string::npos) << message;
  }
}

TEST(TomlConfig, AMissingFileOrAFolderIsNamedForWhatItShouldHaveBeen) {
  test::TemporaryDirectory directory;
  for (const auto& [path, expected] :
       {std::pair<std::string, std::string>{
            "/nonexistent/nope.toml", "variations file '/nonexistent/nope.toml' does not exist"},
        {directory.path().string(), "' is a folder, not a variations file"}}) {
    try {
      read_toml_config(path, "variations file");
      ADD_FAILURE() << path;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace ep
