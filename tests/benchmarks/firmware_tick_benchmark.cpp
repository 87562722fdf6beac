// One tick of the firmware core in RUN (issue 6 target: the controller step under 1 us): the
// motors' replies decoded, the checks, the fixed-point single-neuron controller of the shipped
// trained design as `ep export` writes it, the envelope and six command frames encoded.
// Prints the time per tick; asserts nothing.
#include <benchmark/benchmark.h>

#include "firmware/core/firmware_core.h"
#include "host/design/design_file.h"
#include "host/export/design_export.h"
#include "host/sim/design_model.h"
#include "shared/motor/mit_protocol.h"
#include "tests/support/paths.h"

namespace {

void BM_FirmwareCoreTick(benchmark::State& state) {
  const ep::DesignFile file = ep::load_design_file(ep::test::trained_design_path());
  const ep::RobotModel robot = ep::load_design_model(file, file.config.episode.physics_step_s);
  ep::ExportOptions options;
  options.mode = state.range(0) == 0 ? ep::fixed::ControllerMode::physical
                                     : ep::fixed::ControllerMode::emulated;
  const ep::DesignExport exported = ep::export_design(file, robot, options);
  ep::firmware::FirmwareConfig config;
  ep::firmware::FirmwareCore core;
  core.start(&exported.weights, config);
  // Replies of all six motors, at a walking posture.
  std::array<std::array<std::uint8_t, 8>, 6> replies{};
  for (int joint = 0; joint < 6; ++joint) {
    ep::motor::MotorReply reply;
    reply.motor_id = std::uint8_t(joint + 1);
    reply.position_rad = 0.1f * float(joint - 3);
    reply.velocity_rad_s = 1.5f;
    ep::motor::encode_reply(reply, config.ranges, replies[std::size_t(joint)]);
  }
  auto feed = [&] {
    for (const auto& reply : replies) core.on_frame(std::span(reply).first(ep::motor::kReplySize));
  };
  feed();
  core.tick();  // ARMING -> RUN
  for (auto _ : state) {
    feed();
    const ep::firmware::TickFrames& frames = core.tick();
    benchmark::DoNotOptimize(frames.frames.data());
  }
  if (core.state() != ep::firmware::State::run) state.SkipWithError("core left RUN");
  state.SetLabel(state.range(0) == 0 ? "physical, 6 replies in, 6 commands out"
                                     : "emulated, 6 replies in, 6 commands out");
}
BENCHMARK(BM_FirmwareCoreTick)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
