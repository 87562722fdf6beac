// `ep render DESIGN.json --out FILE.{gif,mp4,png}`: the design walking, drawn offscreen by
// MuJoCo (host/render/), with no display needed.
#include <cmath>
#include <cstdio>
#include <string>

#include "host/config/command_line.h"
#include "host/cli/commands.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/sim/design_model.h"
#include "host/render/episode_video.h"
#include "host/render/video_writer.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    {"out", "FILE", "Output: .mp4 (H.264), .gif, or .png (one frame at --start)."},
    {"seed", "N", "Seed of the episode's initial joint angles (default 1000, unseen in training)."},
    {"width", "PIXELS", "Frame width (default 640)."},
    {"height", "PIXELS", "Frame height (default 480)."},
    {"fps", "N", "Frames per second of episode time (default 30)."},
    {"start", "SECONDS",
     "Episode time of the first frame (default 0; for .png, default the middle)."},
    {"duration", "SECONDS", "Length of the clip (default: to the end of the episode)."},
    {"shadows", "", "Draw shadows and reflections (slower on a software renderer)."},
};

constexpr CommandSpec kCommand{
    "render",
    "Usage: ep render DESIGN.json --out FILE.{gif,mp4,png} [--seed N] [--width W] "
    "[--height H]\n"
    "                 [--fps N] [--start S] [--duration S] [--shadows] [--SETTING VALUE...]\n\n"
    "Simulates one episode of the design and draws it with MuJoCo's renderer offscreen (EGL\n"
    "on Mesa, no display), following the robot from the side; muscles are drawn between\n"
    "their sites, orange by stiffness (darker = stiffer). Prints the rendering rate.\n",
    kOptions, true, 1, "one design file"};

}  // namespace

int run_render(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::string& out = parsed.required("out", "FILE.gif, FILE.mp4 or FILE.png");
  const bool snapshot = render::video_format_for(out) == render::VideoFormat::png;

  DesignFile file = load_design_file(parsed.positional[0]);
  RunConfig config = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  validate_run_config(config);
  render::ClipOptions options;
  if (const std::string* text = parsed.value("width")) {
    options.render.width = int(parse_unsigned("width", *text));
  }
  if (const std::string* text = parsed.value("height")) {
    options.render.height = int(parse_unsigned("height", *text));
  }
  if (const std::string* text = parsed.value("fps"))
    options.frames_per_s = parse_real("fps", *text);
  const double episode_s = config.episode.control_steps * config.episode.control_period_s;
  options.start_s = snapshot ? episode_s / 2 : 0;
  if (const std::string* text = parsed.value("start")) options.start_s = parse_real("start", *text);
  if (const std::string* text = parsed.value("duration")) {
    options.duration_s = parse_real("duration", *text);
  }
  options.render.shadows = options.render.reflections = parsed.has_flag("shadows");
  const std::uint64_t seed =
      parsed.value("seed") ? parse_unsigned("seed", *parsed.value("seed")) : 1000;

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
