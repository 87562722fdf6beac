// One tick of the firmware core in RUN (target: the controller step under 1 us): the
// motors' replies decoded, the checks, the fixed-point single-neuron controller of the shipped
// trained design as `ep export` writes it, the envelope and six command frames encoded.
// Prints the time per tick; reports an error (which fails its smoke test) if the core leaves RUN.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "firmware/core/firmware_core.h"
#include "host/design/design_file.h"
#include "host/export_checks/design_export.h"
#include "host/sim/design_model.h"
#include "shared/motor/mit_protocol.h"
#include "tests/support/paths.h"

namespace {

void BM_FirmwareCoreTick(benchmark::State& state) {
  const ep::DesignFile file = ep::load_design_file(ep::test::trained_design_path());
  const ep::RobotModel robot = ep::load_design_model(file, file.config);
  ep::ExportOptions options;
  options.muscles = state.range(0) == 0 ? ep::MuscleRealization::physical
                                        : ep::MuscleRealization::emulated;
  const ep::DesignExport exported = ep::export_design(file, robot, options);
  ep::motor::ActuatorsConfig config;
  ep::firmware::FirmwareCore core;
  core.start(&exported.weights, config);
  // A moving robot: each joint swings 0.3 rad at 2 Hz, so every reply has a new position that
  // its velocity explains (a robot held still while reporting motion is a stuck encoder, and
  // the core would rightly leave RUN). One second of replies, replayed in a loop: two whole
  // swings, so the replay has no jump the core would reject as implausible.
  constexpr int kTicksPerCycle = 200;  // 1 s at the 5 ms control period
  constexpr float kPeriodS = 0.005f;
  constexpr float kAmplitudeRad = 0.3f;
  constexpr float kAngularFrequency = 2.0f * 3.14159265f * 2.0f;
  std::vector<std::array<ep::can::Frame, 6>> cycle(kTicksPerCycle);
  for (int tick = 0; tick < kTicksPerCycle; ++tick) {
    for (int joint = 0; joint < 6; ++joint) {
      const float phase = kAngularFrequency * kPeriodS * float(tick) + 0.7f * float(joint);
      ep::motor::MotorReply reply;
      reply.motor_id = exported.weights.actuators[std::size_t(joint)].can_id;
      reply.position_rad = kAmplitudeRad * std::sin(phase);
      reply.velocity_rad_s = kAmplitudeRad * kAngularFrequency * std::cos(phase);
      std::array<std::uint8_t, ep::motor::kReplyWithStatusSize> bytes{};
      const std::size_t size = ep::motor::encode_reply(reply, config.ranges, bytes);
      cycle[std::size_t(tick)][std::size_t(joint)] =
          ep::can::make_frame(config.reply_can_id, std::span(bytes).first(size));
    }
  }
  std::size_t next = 0;
  auto feed = [&] {
    for (const ep::can::Frame& reply : cycle[next]) core.on_frame(reply);
    next = (next + 1) % cycle.size();
  };
  core.tick();  // "enter motor mode" to every motor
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
