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

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

TEST(EpExport, WritesWeightsHeaderAndSpecThatReadBack) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "export";
  const ProgramRun run = run_ep("export " + trained() + " --out " + out.string());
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

  const ProgramRun inspect = run_ep("inspect " + (out / "controller.epw").string());
  EXPECT_EQ(inspect.exit_code, 0) << inspect.error;
  EXPECT_NE(inspect.out.find("valid weights file"), std::string::npos);
  EXPECT_NE(inspect.out.find("mode physical"), std::string::npos);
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
  ASSERT_EQ(run_ep("export " + trained() + " --mode emulated --key " +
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
  ASSERT_EQ(run_ep("export " + trained() + " --out " + unsigned_out.string()).exit_code, 0);
  inspect = run_ep("inspect " + (unsigned_out / "controller.epw").string() + " --key " +
                   (keys / "signing.pub").string());
  EXPECT_EQ(inspect.exit_code, 2);
  EXPECT_NE(inspect.error.find("not signed"), std::string::npos);
}

TEST(EpInspect, NamesTheProblemOfACorruptOrTruncatedFile) {
  test::TemporaryDirectory directory;
  const auto out = directory.path() / "export";
  ASSERT_EQ(run_ep("export " + trained() + " --out " + out.string()).exit_code, 0);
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
  const ProgramRun run = run_ep("export " + trained() + " --min-pulley-radius 0.002 --out " +
                                out.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.error.find("cannot be built"), std::string::npos) << run.error;
  EXPECT_NE(run.error.find("knee_ankle_flexor_l: knee pulley radius"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(EpExport, RejectsBadOptions) {
  test::TemporaryDirectory directory;
  const std::string out = " --out " + (directory.path() / "x").string();
  EXPECT_EQ(run_ep("export " + trained() + " --mode hybrid" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + " --max-pulley-radius -1" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + " --can-ids 1,2,3" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + " --can-ids 1,2,3,4,5,5" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + " --motor-directions 1,1,1,1,1,2" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained() + " --key /nonexistent/key" + out).exit_code, 2);
  EXPECT_EQ(run_ep("export " + trained()).exit_code, 2);
  EXPECT_EQ(run_ep("export /nonexistent.json" + out).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "x"));
}

}  // namespace
}  // namespace ep
