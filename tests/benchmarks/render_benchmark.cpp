// Offscreen rendering rate of `ep render` (target: at least 20 frames/s of 640x480 on
// one core). Mesa's llvmpipe is held to one thread (LP_NUM_THREADS=1, set before the GL
// context exists); each frame redraws a recorded state of the shipped trained design walking
// and reads the pixels back, as `ep render` does. Prints frames_per_s; asserts nothing.
#include <cstdlib>

#include <benchmark/benchmark.h>

#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/render/headless_gl_context.h"
#include "host/render/scene_renderer.h"
#include "host/sim/episode_runner.h"
#include "tests/support/paths.h"

namespace {

void BM_RenderFrame(benchmark::State& state) {
  const ep::DesignFile file = ep::load_design_file(ep::test::source_dir() / "models" / "designs" /
                                                   "trained_single_neuron.json");
  ep::RobotModel robot = ep::RobotModel::load(file.model_path, file.config);
  ep::RunConfig config = file.config;
  config.episode.control_steps = 1000;
  ep::EpisodeRecording recording;
  ep::EpisodeRunner(robot, config).run(file.design, 1000, &recording);

  ep::render::HeadlessGlContext context;
  ep::render::RenderOptions options;
  options.width = int(state.range(0));
  options.height = int(state.range(1));
  ep::render::SceneRenderer renderer(robot, options);
  renderer.set_body(file.design.body);
  std::vector<std::uint8_t> rgb;
  std::size_t step = 0;
  for (auto _ : state) {
    renderer.render(recording.steps[step].qpos, rgb);
    benchmark::DoNotOptimize(rgb.data());
    step = (step + 7) % recording.steps.size();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
// Wall time: llvmpipe rasterizes on a thread of its own, which CPU time of this one misses.
BENCHMARK(BM_RenderFrame)
    ->Args({640, 480})
    ->Args({320, 240})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  // One core: llvmpipe would otherwise spread each frame over every core.
  setenv("LP_NUM_THREADS", "1", 1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
