#include "host/render/episode_video.h"

#include <chrono>
#include <cmath>

#include "host/common/input_error.h"
#include "host/render/headless_gl_context.h"
#include "host/render/video_writer.h"
#include "host/sim/episode_runner.h"

namespace ep::render {

ClipStatistics render_episode_clip(const RobotModel& robot, const RunConfig& config,
                                   const Design& design, std::uint64_t seed,
                                   const std::filesystem::path& output,
                                   const ClipOptions& options) {
  const VideoFormat format = video_format_for(output);
  check_video_output(output);
  check_frame_size(robot.model(), options.render);
  if (!(options.frames_per_s > 0 && options.frames_per_s <= 240)) {
    throw InputError("frames per second must be in (0, 240]");
  }
  if (options.start_s < 0 || options.duration_s < 0) {
    throw InputError("start and duration must not be negative");
  }
  EpisodeRecording recording;
  EpisodeResult result;
  {
    EpisodeRunner runner(robot, config);
    result = runner.run(design, seed, &recording);
  }
  ClipStatistics statistics;
  statistics.distance_m = result.distance_m;
  statistics.fell = result.fell;
  statistics.episode_s = double(recording.steps.size()) * config.episode.control_period_s;
  if (recording.steps.empty()) throw InputError("the episode recorded no steps");
  if (options.start_s >= statistics.episode_s) {
    throw InputError("start " + std::to_string(options.start_s) + " s is past the episode's end (" +
                     std::to_string(statistics.episode_s) + " s)");
  }
  const double end_s = options.duration_s > 0
                           ? std::min(statistics.episode_s, options.start_s + options.duration_s)
                           : statistics.episode_s;
  const int frames =
      format == VideoFormat::png
          ? 1
          : std::max(1, int(std::floor((end_s - options.start_s) * options.frames_per_s)));

  HeadlessGlContext context;
  SceneRenderer renderer(robot, options.render);
  renderer.set_body(design.body);
  VideoWriter writer(output, options.render.width, options.render.height, options.frames_per_s);
  std::vector<std::uint8_t> rgb;
  using Clock = std::chrono::steady_clock;
  for (int frame = 0; frame < frames; ++frame) {
    const double time_s = options.start_s + frame / options.frames_per_s;
    const std::size_t step =
        std::min(recording.steps.size() - 1,
                 std::size_t(std::lround(time_s / config.episode.control_period_s)));
    const Clock::time_point start = Clock::now();
    renderer.render(recording.steps[step].qpos, rgb);
    statistics.render_s += std::chrono::duration<double>(Clock::now() - start).count();
    writer.write(rgb);
    ++statistics.frames;
  }
  writer.finish();
  return statistics;
}

}  // namespace ep::render
