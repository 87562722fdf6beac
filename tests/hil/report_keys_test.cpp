// docs/output-keys.md against the HIL's own files: every scenario's report.json and
// actuators.json (run before this test) use only listed keys, listed for them, numbers where the
// unit says a quantity; and once every scenario has run, every key the page lists for them was
// met. The other programs' files are checked by OutputKeys (tests/docs/output_keys_test.cpp).
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/common/json_file.h"
#include "tests/support/output_keys.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

const std::filesystem::path kRuns = EP_HIL_RUNS_DIR;

TEST(HilReportKeys, EveryScenariosReportAndActuatorsFileUseOnlyListedKeys) {
  const test::OutputKeyList list =
      test::read_output_key_list(test::source_dir() / "docs" / "output-keys.md");
  test::SeenKeys seen;
  std::istringstream scenarios(EP_HIL_SCENARIOS);
  int found = 0, expected = 0;
  for (std::string scenario; std::getline(scenarios, scenario, ',');) {
    ++expected;
    const std::filesystem::path report = kRuns / scenario / "report.json";
    if (!std::filesystem::exists(report)) continue;
    ++found;
    for (const auto& [label, name] :
         {std::pair<std::string, std::string>{"report.json", "report.json"},
          {"actuators.json", "actuators.json"}}) {
      const std::filesystem::path file = kRuns / scenario / name;
      for (const std::string& problem :
           test::output_key_problems(read_json_file(file), label, list, seen)) {
        ADD_FAILURE() << file.string() << problem;
      }
    }
  }
  if (found == 0) GTEST_SKIP() << "no scenario ran (no CAN environment)";
  if (found < expected) return;  // a scenario skipped: its keys may be the missing ones
  for (const std::string& unseen :
       test::unseen_output_keys(list, {"report.json", "actuators.json"}, seen)) {
    ADD_FAILURE() << "docs/output-keys.md lists " << unseen << ", which no scenario's file holds";
  }
}

}  // namespace
}  // namespace ep
