// Reading design files (host/design/design_file.h): the shipped design, and every kind of bad
// file gives an InputError that names the problem.
#include "host/design/design_file.h"

#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using nlohmann::json;

json shipped_design_json() {
  json design = json::parse(test::read_file(test::hand_made_design_path()));
  design["model"] = test::model_path().string();
  return design;
}

// Writes the shipped design changed by `edit` and returns the loader's error message.
std::string error_for(const std::function<void(json&)>& edit) {
  test::TemporaryDirectory directory;
  json design = shipped_design_json();
  edit(design);
  const auto path = directory.write("design.json", design.dump(2));
  try {
    load_design_file(path);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "design loaded without error";
  return "";
}

TEST(DesignFile, LoadsTheShippedHandMadeDesign) {
  const DesignFile file = load_design_file(test::hand_made_design_path());
  EXPECT_EQ(file.design.kind, ControllerKind::embodied);
  EXPECT_EQ(file.design.controller.hidden_sizes(), std::vector<int>{1});
  EXPECT_EQ(file.design.controller.input_size(), 12);
  EXPECT_EQ(file.design.controller.output_size(), 20);
  ASSERT_TRUE(file.design.body.has_value());
  EXPECT_EQ(file.design.body->moment_arm_m[0], 0.04);
  EXPECT_EQ(file.design.body->stiffness[8], 707.0);
  EXPECT_EQ(std::filesystem::weakly_canonical(file.model_path),
            std::filesystem::weakly_canonical(test::model_path()));
}

TEST(DesignFile, ConfigSectionOverridesDefaults) {
  test::TemporaryDirectory directory;
  json design = shipped_design_json();
  design["config"] = {{"episode", {{"control_steps", 77}}}};
  const DesignFile file = load_design_file(directory.write("design.json", design.dump()));
  EXPECT_EQ(file.config.episode.control_steps, 77);
  EXPECT_EQ(file.config.episode.control_period_s, 0.005);
}

TEST(DesignFile, MissingFileIsNamed) {
  try {
    load_design_file("/nonexistent/design.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/design.json"), std::string::npos);
  }
}

TEST(DesignFile, MalformedJsonGivesThePosition) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("broken.json", "{\"format\": \"ep-design\",\n \"version\": }");
  try {
    load_design_file(path);
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
    EXPECT_NE(message.find("line 2"), std::string::npos) << message;
  }
}

TEST(DesignFile, UnknownTopLevelKeyIsNamed) {
  const std::string message = error_for([](json& d) { d["weigths"] = 1; });
  EXPECT_NE(message.find("unknown key \"weigths\""), std::string::npos) << message;
}

TEST(DesignFile, WrongFormatOrVersionIsRejected) {
  EXPECT_NE(error_for([](json& d) { d["format"] = "something"; }).find("format"),
            std::string::npos);
  EXPECT_NE(error_for([](json& d) { d["version"] = 99; }).find("version"), std::string::npos);
}

TEST(DesignFile, WrongBodySizeNamesTheField) {
  const std::string message = error_for(
      [](json& d) { d["body"]["moment_arm_m"].erase(d["body"]["moment_arm_m"].begin()); });
  EXPECT_NE(message.find("body.moment_arm_m"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 14 values, found 13"), std::string::npos) << message;
}

TEST(DesignFile, NonNumericWeightNamesItsPosition) {
  const std::string message =
      error_for([](json& d) { d["controller"]["layers"][0]["weights"][0][3] = "x"; });
  EXPECT_NE(message.find("controller.layers[0].weights[0][3]"), std::string::npos) << message;
}

TEST(DesignFile, RaggedWeightRowsAreRejected) {
  const std::string message = error_for([](json& d) {
    d["controller"]["layers"][1]["weights"][4] = {1, 2};
  });
  EXPECT_NE(message.find("controller.layers[1].weights[4]"), std::string::npos) << message;
}

TEST(DesignFile, EmbodiedControllerMustEndInTwentyOutputs) {
  const std::string message = error_for([](json& d) {
    auto& layer = d["controller"]["layers"][1];
    layer["weights"].erase(layer["weights"].begin());
    layer["bias"].erase(layer["bias"].begin());
  });
  EXPECT_NE(message.find("20 outputs"), std::string::npos) << message;
}

TEST(DesignFile, LayersThatDoNotChainAreRejected) {
  const std::string message = error_for([](json& d) {
    d["controller"]["layers"][1]["weights"] = json(20, json{1, 1});
  });
  EXPECT_NE(message.find("inputs"), std::string::npos) << message;
}

TEST(DesignFile, EmbodiedDesignNeedsABodyAndConventionalHasNone) {
  EXPECT_NE(error_for([](json& d) { d.erase("body"); }).find("needs \"body\""), std::string::npos);
  const std::string message = error_for([](json& d) {
    d["controller"]["kind"] = "conventional";
    auto& layer = d["controller"]["layers"][1];
    layer["weights"] = json(6, json{1.0});
    layer["bias"] = json(6, 0.0);
  });
  EXPECT_NE(message.find("conventional design has no body"), std::string::npos) << message;
}

TEST(DesignFile, BadConfigValueNamesTheFileAndKey) {
  const std::string message = error_for([](json& d) {
    d["config"] = {{"reward", {{"alpha", -1}}}};
  });
  EXPECT_NE(message.find("reward.alpha"), std::string::npos) << message;
  EXPECT_NE(message.find("design.json"), std::string::npos) << message;
}

TEST(DesignFile, UnknownActivationIsNamed) {
  const std::string message =
      error_for([](json& d) { d["controller"]["layers"][0]["activation"] = "relu"; });
  EXPECT_NE(message.find("\"relu\""), std::string::npos) << message;
}

}  // namespace
}  // namespace ep
