// `ep hil` and `ep telemetry` on bad input and without a bus: a clear message naming the problem
// and exit status 2 (3 for a telemetry wait that timed out), nothing run.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/run_ep.h"
#include "tests/support/temporary_directory.h"

namespace ep {
namespace {

using test::run_ep;

const std::string kDesign = std::string(EP_SOURCE_DIR) + "/models/designs/trained_single_neuron.json";

class EpHilCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new test::TemporaryDirectory;
    const test::ProgramRun run =
        run_ep("export " + kDesign + " --tolerance-robots 0 --linear-fit-postures 1 --out " +
               directory_->path().string() + "/export");
    ASSERT_EQ(run.exit_code, 0) << run.error;
    weights_ = directory_->path().string() + "/export/controller.epw";
  }
  static void TearDownTestSuite() { delete directory_; }

  static test::TemporaryDirectory* directory_;
  static std::string weights_;
};

test::TemporaryDirectory* EpHilCli::directory_ = nullptr;
std::string EpHilCli::weights_;

void expect_refused(const std::string& arguments, const std::string& named, int code = 2) {
  const test::ProgramRun run = run_ep(arguments);
  EXPECT_EQ(run.exit_code, code) << arguments << "\n" << run.out << run.error;
  EXPECT_NE(run.error.find(named), std::string::npos) << arguments << "\n" << run.error;
}

TEST_F(EpHilCli, NamesWhatIsMissingOrMalformed) {
  expect_refused("hil --weights " + weights_ + " --can vcan0", "--design DESIGN.json is required");
  expect_refused("hil --design " + kDesign + " --can vcan0", "--weights FILE.epw is required");
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --speed 3",
                 "unknown option '--speed'");
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --dds-domain 999",
                 "option '--dds-domain' is out of range: 999 is not in [0, 232]");
  const std::string scenario =
      directory_->write("bad.json", R"({"format": "ep-hil-scenario", "version": 1, "seeds": 3})")
          .string();
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --scenario " + scenario,
                 "seeds must be a non-empty array");
  const std::string not_weights = directory_->write("x.epw", "not a weights file").string();
  expect_refused("hil --design " + kDesign + " --weights " + not_weights + " --can vcan0",
                 "does not verify");
}

TEST_F(EpHilCli, RefusesAnActuatorsFileWhoseDriversCannotCarryTheWeights) {
  const std::string narrow =
      directory_->write("narrow.json", R"({"format": "ep-actuators", "version": 2,
          "ranges": {"velocity_rad_s": [-20, 20]}})").string();
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --actuators " + narrow +
                     " --can vcan0 --out " + directory_->path().string() + "/narrow",
                 "ranges.velocity_rad_s");
  const std::string old = directory_->write("old.json", R"({"format": "ep-actuators", "version": 1})")
                              .string();
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --actuators " + old +
                     " --can vcan0 --out " + directory_->path().string() + "/old",
                 "old.json");
}

TEST_F(EpHilCli, RefusesASecondSyncProducerInRealTimeWhereNobodySendsSync) {
  const std::string scenario = directory_->write("second.json", R"({"format": "ep-hil-scenario",
      "version": 1, "name": "second", "faults": [{"type": "second_sync", "start_step": 10}]})")
                                   .string();
  expect_refused("hil --design " + kDesign + " --weights " + weights_ + " --scenario " + scenario +
                     " --realtime --can vcan0 --out " + directory_->path().string() + "/second",
                 "second_sync fault needs lockstep");
}

TEST_F(EpHilCli, AMissingBusIsNamed) {
  // Here the kernel may have no CAN at all, or no such interface: either way it says so.
  const test::ProgramRun run = run_ep("hil --design " + kDesign + " --weights " + weights_ +
                                      " --can ep_no_such_bus0 --out " +
                                      directory_->path().string() + "/out");
  EXPECT_EQ(run.exit_code, 2) << run.out << run.error;
  EXPECT_TRUE(run.error.find("SocketCAN") != std::string::npos ||
              run.error.find("ep_no_such_bus0") != std::string::npos)
      << run.error;
}

TEST(EpTelemetryCli, RefusesBadOptionsAndReportsATimeout) {
  expect_refused("telemetry --count 0", "option '--count' is out of range: 0 is not in [1, 2^53]");
  expect_refused("telemetry --domain 300", "option '--domain' is out of range: 300 is not in [0, 232]");
  expect_refused("telemetry --timeout -1", "--timeout");
  expect_refused("telemetry extra", "no positional arguments");
  // Nobody publishes on this domain: the wait ends at the timeout, with exit status 3.
  expect_refused("telemetry --domain 231 --count 1 --timeout 0.5", "no samples on domain 231", 3);
  // Without --count too: a wait that heard nothing is no success.
  expect_refused("telemetry --domain 231 --timeout 0.5", "no samples on domain 231", 3);
}

}  // namespace
}  // namespace ep
