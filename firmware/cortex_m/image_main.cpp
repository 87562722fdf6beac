// A bare-metal image around firmware/core, built only with toolchains/arm-none-eabi.cmake: the
// weights come compiled in (the C header form of `ep export`, here a placeholder array the
// board's build replaces with DIR/controller.h), the bus and the clock are the board's. It
// exists so CI can link the core for a Cortex-M and check the image has no heap and no
// exception tables (tests/firmware/cortex_m_build.sh).
#include <cstdint>

#include "firmware/core/firmware_core.h"
#include "shared/weights/weights_file.h"

namespace {

// Replaced by a board build with the bytes of controller.h; these are refused by the reader,
// which then sends the core to SAFE (weights_rejected) as it should.
const std::uint8_t kPlaceholderWeights[16] = {};

ep::fixed::ControllerWeights g_weights;
ep::firmware::FirmwareCore g_core;

}  // namespace

// The board's CAN driver: frames to send (here: counted only).
volatile std::uint32_t g_frames_out = 0;

int main() {
  const ep::weights::ReadResult result =
      ep::weights::read_weights(kPlaceholderWeights, nullptr, g_weights);
  g_core.start(result.ok() ? &g_weights : nullptr, ep::motor::ActuatorsConfig{});
  for (int tick = 0; tick < 1000; ++tick) {
    const ep::firmware::TickFrames& frames = g_core.tick();
    g_frames_out = g_frames_out + std::uint32_t(frames.count);
  }
  return g_core.state() == ep::firmware::State::safe ? 0 : 1;
}
