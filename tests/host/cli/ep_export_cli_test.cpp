// `ep export`, `ep keygen` and `ep inspect` as users call them: the files written, that the
// firmware's reader accepts them, signing, and the errors for bad input and unbuildable designs.
#include <sys/stat.h>

#include <fstream>

#include <gtest/gtest.h>

#include "host/common/json_file.h"
#include "shared/weights/weights_file.h"
#include "tests/support/paths.h"
#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using test::ProgramRun;
using test::run_ep;

std::string trained() { return test::trained_design_path().string(); }

// The export without its tolerance analysis and with a one-posture linear-spring walk: what
// the tests of the weights and the spec's other parts need, in seconds rather than minutes.
const std::string kQuick = " --tolerance-robots 0 --linear-fit-postures 1";

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

TEST(EpExport, WritesWeightsHeaderAndSpecThatReadBack) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "export";
  const ProgramRun run = run_ep("export " + trained() + kQuick + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.out.find("open loop, 20000 held-out observations"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("closed loop, 3 seeds x 5000 steps"), std::string::npos);
  for (const char* name : {"controller.epw", "controller.h", "muscles.json", "muscles.csv",
                           "muscles.md", "muscles.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / name)) << name;
  }
  fixed::ControllerWeights weights;
  const auto bytes = read_bytes(out / "controller.epw");
  EXPECT_TRUE(weights::read_weights(bytes, nullptr, weights).ok());
  EXPECT_EQ(weights.output, fixed::ControllerOutput::muscle_forces);
  EXPECT_EQ(weights.muscles, body::MuscleRealization::physical);
  EXPECT_EQ(weights.layers[0].outputs, 1);
  const std::string header = test::read_file(out / "controller.h");
  EXPECT_NE(header.find("#define EP_CONTROLLER_WEIGHTS_SIZE " + std::to_string(bytes.size()) + "u"),
            std::string::npos);
  const nlohmann::json spec = read_json_file(out / "muscles.json");
  EXPECT_TRUE(spec["buildable"].get<bool>());
  EXPECT_EQ(spec["muscles"].size(), 20u);
  EXPECT_GT(spec["scale_a"].get<double>(), 0.0);
  EXPECT_TRUE(spec["tolerance_check"].is_null());
  EXPECT_EQ(spec["linear_fit_walk"]["episode_count"], 1);
  for (const nlohmann::json& muscle : spec["muscles"]) {
    // The table runs from slack to the worst-case extension, force growing as z^2.
    const nlohmann::json& table = muscle["force_extension"];
    ASSERT_EQ(table.size(), 6u);
    EXPECT_EQ(table[0]["force_n"], 0.0);
    EXPECT_NEAR(table[5]["extension_mm"].get<double>(), muscle["max_extension_mm"].get<double>(),
                1e-9);
    EXPECT_NEAR(table[5]["force_n"].get<double>(), muscle["max_force_n"].get<double>(),
                1e-9 * (1.0 + muscle["max_force_n"].get<double>()));
    EXPECT_NEAR(table[3]["length_mm"].get<double>() - table[3]["extension_mm"].get<double>(),
                muscle["natural_length_mm"].get<double>(), 1e-9);
    const nlohmann::json& linear = muscle["linear_fit"];
    EXPECT_GE(linear["rate_n_per_mm"].get<double>(), 0.0);
    EXPECT_GE(linear["preload_n"].get<double>(), 0.0);
    EXPECT_TRUE(muscle["tolerance"].is_null());
  }
  EXPECT_NE(test::read_file(out / "muscles.md").find("## Linear springs to order"),
            std::string::npos);

  const ProgramRun inspect = run_ep("inspect " + (out / "controller.epw").string());
  EXPECT_EQ(inspect.exit_code, 0) << inspect.error;
  EXPECT_NE(inspect.out.find("valid weights file"), std::string::npos);
  EXPECT_NE(inspect.out.find("mode physical"), std::string::npos);
}

// A small tolerance analysis (four robots, one posture, the training step): every muscle gets
// its +-, the same on both legs, and the joint check says how many robots walked.
TEST(EpExport, StatesEachMusclesToleranceAndTheirJointCheck) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "export";
  const ProgramRun run =
      run_ep("export " + trained() + " --out " + out.string() +
             " --tolerance-robots 4 --tolerance-postures 1 --physics-step 0.0025"
             " --linear-fit-postures 1");
  ASSERT_EQ(run.exit_code, 0) << run.error;
  EXPECT_NE(run.error.find("ep export: hip_extensor spring_rate_percent done"), std::string::npos)
      << run.error;
  const nlohmann::json spec = read_json_file(out / "muscles.json");
  const nlohmann::json& check = spec["tolerance_check"];
  ASSERT_TRUE(check.is_object());
  EXPECT_EQ(check["robots"], 4);
  const double rate = check["success_rate"].get<double>();
  EXPECT_TRUE(rate == 0.0 || rate == 0.25 || rate == 0.5 || rate == 0.75 || rate == 1.0) << rate;
  EXPECT_EQ(check["met"].get<bool>(), rate >= 0.95);
  // Beside the check on robots as modelled: the same count drawn from the variations file.
  for (const char* key : {"exact_muscles", "stated_tolerances"}) {
    const double drawn = check["on_drawn_robots"][key]["success_rate"].get<double>();
    EXPECT_TRUE(drawn == 0.0 || drawn == 0.25 || drawn == 0.5 || drawn == 0.75 || drawn == 1.0)
        << key << " " << drawn;
  }
  EXPECT_EQ(check["on_drawn_robots"]["stated_tolerances"]["factor"], check["factor"]);
  EXPECT_EQ(check["on_drawn_robots"]["exact_muscles"]["factor"], 0.0);
  EXPECT_NE(run.out.find("on 4 robots drawn from the variations file: "), std::string::npos)
      << run.out;
  ASSERT_EQ(spec["muscles"].size(), 20u);
  for (std::size_t row = 0; row < 10; ++row) {
    const nlohmann::json& left = spec["muscles"][row]["tolerance"];
    const nlohmann::json& right = spec["muscles"][row + 10]["tolerance"];
    ASSERT_TRUE(left.is_object()) << row;
    EXPECT_EQ(left, right) << row;
    for (const char* key : {"spring_rate_percent", "natural_length_mm", "pulley_radius_mm"}) {
      EXPECT_GE(left[key].get<double>(), 0.0) << key;
    }
  }
  const std::string csv = test::read_file(out / "muscles.csv");
  EXPECT_NE(csv.find("tolerance_spring_rate_percent,tolerance_natural_length_mm,"
                     "tolerance_pulley_radius_mm,linear_rate_n_per_mm"),
            std::string::npos);
  const std::string sheet = test::read_file(out / "muscles.md");
  EXPECT_NE(sheet.find("## Tolerances"), std::string::npos);
  EXPECT_NE(sheet.find(check["met"].get<bool>() ? "**Tolerances" : "**Tolerances not met"),
            std::string::npos);
}

TEST(EpExport, SignedFilesVerifyOnlyWithTheirKey) {
  test::TemporaryDirectory directory;
  const auto keys = directory.path() / "keys";
  ASSERT_EQ(run_ep("keygen --out " + keys.string()).exit_code, 0);
  struct stat status {};
  ASSERT_EQ(stat((keys / "signing.key").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0600u);
  EXPECT_EQ(run_ep("keygen --out " + keys.string()).exit_code, 2);  // never overwrites a key
  const auto out = directory.path() / "signed";
  ASSERT_EQ(run_ep("export " + trained() + kQuick + " --mode emulated --key " +
                   (keys / "signing.key").string() + " --out " + out.string())
                .exit_code,
            0);
  const std::string file = (out / "controller.epw").string();
  ProgramRun inspect = run_ep("inspect " + file + " --key " + (keys / "signing.pub").string());
  EXPECT_EQ(inspect.exit_code, 0) << inspect.error;
  EXPECT_NE(inspect.out.find("signature verified"), std::string::npos);
  EXPECT_NE(inspect.out.find("mode emulated"), std::string::npos);
  inspect = run_ep("inspect " + file);
  EXPECT_EQ(inspect.exit_code, 0);
  EXPECT_NE(inspect.out.find("signed (not checked"), std::string::npos);

  const auto other = directory.path() / "other";
  ASSERT_EQ(run_ep("keygen --out " + other.string()).exit_code, 0);
  inspect = run_ep("inspect " + file + " --key " + (other / "signing.pub").string());
  EXPECT_EQ(inspect.exit_code, 2);
  EXPECT_NE(inspect.error.find("signature does not verify"), std::string::npos) << inspect.error;

  const auto unsigned_out = directory.path() / "unsigned";
  ASSERT_EQ(run_ep("export " + trained() + kQuick + " --out " + unsigned_out.string()).exit_code,
            0);
  inspect = run_ep("inspect " + (unsigned_out / "controller.epw").string() + " --key " +
                   (keys / "signing.pub").string());
  EXPECT_EQ(inspect.exit_code, 2);
  EXPECT_NE(inspect.error.find("not signed"), std::string::npos);
}

TEST(EpInspect, NamesTheProblemOfACorruptOrTruncatedFile) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "export";
  ASSERT_EQ(run_ep("export " + trained() + kQuick + " --out " + out.string()).exit_code, 0);
  std::vector<std::uint8_t> bytes = read_bytes(out / "controller.epw");
  auto write = [&](const std::vector<std::uint8_t>& content) {
    std::ofstream stream(directory.path() / "bad.epw", std::ios::binary);
    stream.write(reinterpret_cast<const char*>(content.data()), std::streamsize(content.size()));
  };
  const std::string bad = (directory.path() / "bad.epw").string();
  std::vector<std::uint8_t> corrupted = bytes;
  corrupted[200] ^= 0x10;
  write(corrupted);
  ProgramRun inspect = run_ep("inspect " + bad);
  EXPECT_EQ(inspect.exit_code, 2);
  EXPECT_NE(inspect.error.find("CRC mismatch"), std::string::npos) << inspect.error;
  write(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 300));
  inspect = run_ep("inspect " + bad);
  EXPECT_EQ(inspect.exit_code, 2);
  EXPECT_NE(inspect.error.find("truncated"), std::string::npos) << inspect.error;
  write({'h', 'e', 'l', 'l', 'o'});
  EXPECT_EQ(run_ep("inspect " + bad).exit_code, 2);
  EXPECT_EQ(run_ep("inspect " + (directory.path() / "missing.epw").string()).exit_code, 2);
}

TEST(EpExport, RefusesAnUnbuildableBodyAndWritesNothing) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "refused";
  const ProgramRun run = run_ep("export " + trained() + kQuick +
                                " --min-pulley-radius 0.002 --out " + out.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("cannot be built"), std::string::npos) << run.error;
  EXPECT_NE(run.error.find("knee_ankle_flexor_l: knee pulley radius"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(EpExport, RejectsBadOptions) {
  test::TemporaryDirectory directory;
  const std::string out = " --out " + (directory.path() / "x").string();
  EXPECT_EQ(run_ep("export " + trained() + kQuick + " --mode hybrid" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + kQuick + " --max-pulley-radius -1" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + kQuick + " --can-ids 1,2,3" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + kQuick + " --can-ids 1,2,3,4,5,5" + out).exit_code, 2);
  EXPECT_EQ(
      run_ep("export " + trained() + kQuick + " --motor-directions 1,1,1,1,1,2" + out).exit_code,
      2);
  EXPECT_EQ(run_ep("export " + trained() + kQuick + " --key /nonexistent/key" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained()).exit_code, 2);
  EXPECT_EQ(run_ep("export /nonexistent.json" + out).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "x"));
}

}  // namespace
}  // namespace ep
