// `ep render DESIGN.json --out FILE.{gif,mp4,png}`: the design walking, drawn offscreen by
// MuJoCo (host/render/), with no display needed.
#include <cmath>
#include <cstdio>
#include <string>

#include "host/cli/commands.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/render/episode_video.h"
#include "host/render/video_writer.h"
#include "host/sim/design_model.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("out", "FILE", "Output: .mp4 (H.264), .gif, or .png (one frame at --start)."),
    integer_option("seed", "N", "Seed of the episode's initial joint angles (unseen in training).",
                   0, util::kLargestExactInteger, 1000),
    integer_option("width", "PIXELS",
                   "Frame width (at most the model's <visual><global offwidth>).", 16, 8192,
                   render::RenderOptions{}.width),
    integer_option("height", "PIXELS",
                   "Frame height (at most the model's <visual><global offheight>).", 16, 8192,
                   render::RenderOptions{}.height),
    real_option("fps", "N", "1/s", "Frames per second of episode time.", 0.0, 240.0, true,
                render::ClipOptions{}.frames_per_s),
    real_option("start", "SECONDS", "s",
                "Episode time of the first frame (default 0; for .png, the middle).", 0.0, 1e6),
    real_option("duration", "SECONDS", "s",
                "Length of the clip (default: to the end of the episode).", 0.0, 1e6, true),
    flag_option("shadows", "Draw shadows and reflections (slower on a software renderer)."),
};

constexpr CommandSpec kCommand{
    "render",
    "Usage: ep render DESIGN.json --out FILE.{gif,mp4,png} [--seed N] [--width W] "
    "[--height H]\n"
    "                 [--fps N] [--start S] [--duration S] [--shadows] [--SETTING VALUE...]\n\n"
    "Simulates one episode of the design and draws it with MuJoCo's renderer offscreen (EGL\n"
    "on Mesa, no display), following the robot from the side; muscles are drawn between\n"
    "their sites, orange by stiffness (darker = stiffer). Prints the rendering rate.\n",
    kOptions,
    kJudgingSettingGroups,
    1,
    "one design file"};

}  // namespace

int run_render(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::string& out = parsed.required("out", "FILE.gif, FILE.mp4 or FILE.png");
  require_output_file("--out", out);
  const bool snapshot = render::video_format_for(out) == render::VideoFormat::png;

  DesignFile file = load_design_file(parsed.positional[0]);
  RunConfig config = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  validate_run_config(config);
  render::ClipOptions options;
  options.render.width = int(parsed.integer("width"));
  options.render.height = int(parsed.integer("height"));
  options.frames_per_s = parsed.real("fps");
  const double episode_s = config.episode.control_steps * config.episode.control_period_s;
  options.start_s = parsed.given("start") ? parsed.real("start") : snapshot ? episode_s / 2 : 0;
  if (parsed.given("duration")) options.duration_s = parsed.real("duration");
  options.render.shadows = options.render.reflections = parsed.has_flag("shadows");
  const std::uint64_t seed = std::uint64_t(parsed.integer("seed"));

  RobotModel robot = load_design_model(file, config);
  const render::ClipStatistics statistics =
      render::render_episode_clip(robot, config, file.design, seed, out, options);
  std::printf("wrote %s: %d frame%s of %dx%d; episode seed %llu walked %.2f m%s\n", out.c_str(),
              statistics.frames, statistics.frames == 1 ? "" : "s", options.render.width,
              options.render.height, static_cast<unsigned long long>(seed), statistics.distance_m,
              statistics.fell ? " (fell)" : "");
  std::printf("rendering: %.1f frames/s (%.1f ms per frame, drawing and reading back)\n",
              statistics.frames / std::max(1e-9, statistics.render_s),
              1e3 * statistics.render_s / std::max(1, statistics.frames));
  return 0;
}

}  // namespace ep::cli
