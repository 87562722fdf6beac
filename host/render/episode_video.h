// A design's episode as a video or a snapshot: the episode is simulated once with recording,
// then each frame redraws the recorded state nearest its time (no physics while drawing).
#pragma once

#include <cstdint>
#include <filesystem>

#include "host/config/run_config.h"
#include "host/design/design.h"
#include "host/render/scene_renderer.h"
#include "host/sim/robot_model.h"

namespace ep::render {

struct ClipOptions {
  RenderOptions render;
  double frames_per_s = 30;
  double start_s = 0;     // episode time of the first frame (the snapshot's time for .png)
  double duration_s = 0;  // 0: to the end of the episode
};

struct ClipStatistics {
  int frames = 0;
  double render_s = 0;    // drawing and reading pixels back, summed over frames
  double episode_s = 0;   // simulated episode length
  double distance_m = 0;  // the episode's q_T
  bool fell = false;
};

// Writes `output` (.mp4, .gif or .png, video_writer.h). Throws InputError for bad options, a
// design that does not fit the model, or a failed encode.
ClipStatistics render_episode_clip(const RobotModel& robot, const RunConfig& config,
                                   const Design& design, std::uint64_t seed,
                                   const std::filesystem::path& output, const ClipOptions& options);

}  // namespace ep::render
