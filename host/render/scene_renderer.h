// Draws the robot model with MuJoCo's renderer into an offscreen buffer and reads the pixels
// back: a camera that follows the torso from the side, the muscles drawn as lines between
// their sites (the model's spatial tendons), colored by the design's stiffness.
// Needs a current OpenGL context (headless_gl_context.h) on the calling thread.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "host/sim/mujoco_handles.h"
#include "host/sim/robot_model.h"
#include "shared/body/body_network.h"

namespace ep::render {

struct RenderOptions {
  int width = 640;
  int height = 480;
  // Shadows and reflections cost most of llvmpipe's time per frame; off by default.
  bool shadows = false;
  bool reflections = false;
  // Multisample antialiasing of the offscreen buffer; each sample costs llvmpipe about as much
  // as a frame without it (the model's default is 4).
  int multisamples = 0;
  // Facets of spheres, capsules and cylinders around and along (MuJoCo's defaults: 28 and 16).
  int slices = 16;
  int stacks = 8;
  double camera_distance_m = 1.6;
  double camera_elevation_deg = -12;
  double camera_azimuth_deg = 90;  // looking along +y: the robot walks left to right
};

// Throws InputError if the frame size is below 16x16 or beyond the model's offscreen buffer
// (<visual><global offwidth offheight>).
void check_frame_size(const mjModel& model, const RenderOptions& options);

class SceneRenderer {
 public:
  // Copies the model (colors are changed per design); throws InputError if the size exceeds
  // the model's offscreen buffer (<visual><global offwidth offheight>).
  SceneRenderer(const RobotModel& robot, const RenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Colors each leg's muscles orange by stiffness (darker = stiffer, the paper's Fig. 6);
  // muscles that cannot be built (k <= 0 or a moment arm <= 0) grey. Without a body (a
  // conventional controller) the tendons are hidden: that robot has no muscles.
  void set_body(const std::optional<body::BodyDesign<double>>& design);

  // Renders the state in `qpos` (nq) into `rgb`: width * height * 3 bytes, rows top to bottom.
  void render(const std::vector<double>& qpos, std::vector<std::uint8_t>& rgb);

  const RenderOptions& options() const { return options_; }

 private:
  const RobotModel& robot_;
  RenderOptions options_;
  ModelHandle model_;
  DataHandle data_;
  mjvScene scene_{};
  mjvCamera camera_{};
  mjvOption visual_options_{};
  mjrContext context_{};
  std::vector<std::uint8_t> bottom_up_;
};

}  // namespace ep::render
