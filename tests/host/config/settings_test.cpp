// The settings table (host/config/settings.h): defaults, parsing, range checks, round trips.
#include "host/config/settings.h"

#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/input_error.h"

namespace ep {
namespace {

using nlohmann::json;

// Runs `action`, expects an InputError, and returns its message.
template <typename Action>
std::string input_error_message(Action action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(Settings, DefaultsAreThePaperAndDesignValues) {
  const RunConfig config = default_run_config();
  EXPECT_EQ(config.episode.control_period_s, 0.005);
  EXPECT_EQ(config.episode.physics_step_s, 0.0025);
  EXPECT_EQ(config.episode.control_steps, 5000);
  EXPECT_EQ(config.episode.muscles, MuscleRealization::physical);
  EXPECT_EQ(config.actuator.peak_torque_nm[0], 12.0);
  EXPECT_EQ(config.actuator.rated_torque_nm[5], 6.0);
  EXPECT_EQ(config.actuator.no_load_speed_rad_s[3], 38.0);
  EXPECT_EQ(config.reward.success_distance_m, 15.0);
  EXPECT_NO_THROW(validate_run_config(config));
}

TEST(Settings, EveryKeyIsUniqueAndDocumented) {
  std::set<std::string_view> keys;
  for (const SettingInfo& info : setting_infos()) {
    EXPECT_TRUE(keys.insert(info.key).second) << "duplicate key " << info.key;
    EXPECT_FALSE(info.description.empty()) << info.key;
    EXPECT_FALSE(info.default_text.empty()) << info.key;
    EXPECT_NE(info.key.find('.'), std::string_view::npos) << info.key;
  }
  EXPECT_EQ(keys.size(), setting_infos().size());
}

TEST(Settings, NestedJsonOverridesDefaults) {
  RunConfig config = default_run_config();
  apply_config_json(config,
                    json::parse(R"({"episode": {"control_steps": 100, "muscles": "emulated"},
                                    "reward": {"alpha": 0.5},
                                    "actuator": {"peak_torque_nm": [1, 2, 3, 4, 5, 6]}})"),
                    "test");
  EXPECT_EQ(config.episode.control_steps, 100);
  EXPECT_EQ(config.episode.muscles, MuscleRealization::emulated);
  EXPECT_EQ(config.reward.alpha, 0.5);
  EXPECT_EQ(config.actuator.peak_torque_nm, (JointArray{1, 2, 3, 4, 5, 6}));
}

TEST(Settings, OneNumberSetsAllJoints) {
  RunConfig config = default_run_config();
  apply_setting_text(config, "actuator.peak_torque_nm", "7.5");
  EXPECT_EQ(config.actuator.peak_torque_nm, (JointArray{7.5, 7.5, 7.5, 7.5, 7.5, 7.5}));
}

TEST(Settings, UnknownKeyIsNamed) {
  RunConfig config = default_run_config();
  const std::string message = input_error_message(
      [&] { apply_config_json(config, json::parse(R"({"episode": {"steps": 3}})"), "file.json"); });
  EXPECT_NE(message.find("file.json"), std::string::npos) << message;
  EXPECT_NE(message.find("episode.steps"), std::string::npos) << message;
}

TEST(Settings, OutOfRangeValueNamesKeyRangeAndUnit) {
  RunConfig config = default_run_config();
  const std::string message =
      input_error_message([&] { apply_setting_text(config, "episode.physics_step_s", "0.5"); });
  EXPECT_NE(message.find("episode.physics_step_s"), std::string::npos) << message;
  EXPECT_NE(message.find("outside"), std::string::npos) << message;
  EXPECT_NE(message.find(" s"), std::string::npos) << message;
  EXPECT_EQ(config.episode.physics_step_s, 0.0025) << "a rejected value must not be applied";
}

TEST(Settings, WrongTypesAreRejected) {
  RunConfig config = default_run_config();
  EXPECT_THROW(apply_setting(config, "episode.control_steps", json(2.5)), InputError);
  EXPECT_THROW(apply_setting(config, "reward.alpha", json("high")), InputError);
  EXPECT_THROW(apply_setting(config, "episode.muscles", json("rubber")), InputError);
  EXPECT_THROW(apply_setting(config, "actuator.peak_torque_nm", json::parse("[1, 2, 3]")),
               InputError);
  EXPECT_THROW(apply_config_json(config, json(3), "test"), InputError);
}

TEST(Settings, ControlPeriodMustBeAWholeNumberOfPhysicsSteps) {
  RunConfig config = default_run_config();
  config.episode.physics_step_s = 0.003;
  EXPECT_THROW(validate_run_config(config), InputError);
  config.episode.physics_step_s = 0.0005;  // 10 steps
  EXPECT_NO_THROW(validate_run_config(config));
  config.episode.physics_step_s = 0.01;  // longer than the control period
  EXPECT_THROW(validate_run_config(config), InputError);
}

TEST(Settings, InitialAngleRangeMustBeOrdered) {
  RunConfig config = default_run_config();
  config.episode.initial_angle_min_rad[2] = 0.3;
  const std::string message = input_error_message([&] { validate_run_config(config); });
  EXPECT_NE(message.find("ankle_l"), std::string::npos) << message;
}

TEST(Settings, JsonRoundTripKeepsEveryValue) {
  RunConfig config = default_run_config();
  config.episode.control_steps = 123;
  config.episode.muscles = MuscleRealization::emulated;
  config.actuator.no_load_speed_rad_s = {1, 2, 3, 4, 5, 6};
  config.reward.gamma = 0.25;
  RunConfig read_back = default_run_config();
  apply_config_json(read_back, run_config_to_json(config), "round trip");
  EXPECT_EQ(run_config_to_json(read_back), run_config_to_json(config));
  EXPECT_EQ(read_back.episode.control_steps, 123);
  EXPECT_EQ(read_back.actuator.no_load_speed_rad_s, config.actuator.no_load_speed_rad_s);
}

}  // namespace
}  // namespace ep
