#include "host/render/scene_renderer.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "host/common/input_error.h"
#include "host/report/muscle_color.h"

namespace ep::render {
namespace {

constexpr int kMaxGeoms = 2000;

}  // namespace

void check_frame_size(const mjModel& model, const RenderOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > model.vis.global.offwidth ||
      options.height > model.vis.global.offheight) {
    throw InputError("frame size " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + " is outside 16x16 .. " +
                     std::to_string(model.vis.global.offwidth) + "x" +
                     std::to_string(model.vis.global.offheight) +
                     " (the model's <visual><global offwidth offheight>)");
  }
}

SceneRenderer::SceneRenderer(const RobotModel& robot, const RenderOptions& options)
    : robot_(robot), options_(options), model_(mj_copyModel(nullptr, &robot.model())) {
  if (!model_) throw InputError("cannot copy the robot model for rendering");
  check_frame_size(*model_, options);
  model_->vis.quality.offsamples = options.multisamples;
  model_->vis.quality.numslices = options.slices;
  model_->vis.quality.numstacks = options.stacks;
  data_.reset(mj_makeData(model_.get()));
  mjv_defaultScene(&scene_);
  mjv_makeScene(model_.get(), &scene_, kMaxGeoms);
  mjv_defaultOption(&visual_options_);
  visual_options_.flags[mjVIS_TENDON] = 1;
  scene_.flags[mjRND_SHADOW] = options.shadows;
  scene_.flags[mjRND_REFLECTION] = options.reflections;
  mjv_defaultCamera(&camera_);
  // A free camera re-aimed at the torso every frame (render()): it follows the robot exactly,
  // whatever frames are drawn in whatever order.
  camera_.type = mjCAMERA_FREE;
  camera_.distance = options.camera_distance_m;
  camera_.elevation = options.camera_elevation_deg;
  camera_.azimuth = options.camera_azimuth_deg;
  mjr_defaultContext(&context_);
  mjr_makeContext(model_.get(), &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw InputError("MuJoCo could not make its offscreen framebuffer");
  }
  bottom_up_.resize(std::size_t(options.width) * std::size_t(options.height) * 3);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::set_body(const std::optional<body::BodyDesign<double>>& design) {
  const auto colors =
      design ? report::muscle_colors(*design) : std::array<report::Rgb, body::kMusclesPerLeg>{};
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      float* rgba = model_->tendon_rgba + 4 * robot_.muscle_tendon(leg, muscle);
      const report::Rgb& color = colors[std::size_t(muscle)];
      rgba[0] = float(color.red);
      rgba[1] = float(color.green);
      rgba[2] = float(color.blue);
      rgba[3] = design ? 1.0f : 0.0f;
    }
  }
}

void SceneRenderer::render(const std::vector<double>& qpos, std::vector<std::uint8_t>& rgb) {
  if (int(qpos.size()) != model_->nq) {
    throw InputError("state has " + std::to_string(qpos.size()) + " positions, the model " +
                     std::to_string(model_->nq));
  }
  std::copy(qpos.begin(), qpos.end(), data_->qpos);
  mj_forward(model_.get(), data_.get());
  for (int axis = 0; axis < 3; ++axis) {
    camera_.lookat[axis] = data_->xpos[3 * robot_.torso_body() + axis];
  }
  mjv_updateScene(model_.get(), data_.get(), &visual_options_, nullptr, &camera_, mjCAT_ALL,
                  &scene_);
  const mjrRect viewport = {0, 0, options_.width, options_.height};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  // OpenGL rows run bottom-up; images top-down.
  const std::size_t row_bytes = std::size_t(options_.width) * 3;
  rgb.resize(bottom_up_.size());
  for (int row = 0; row < options_.height; ++row) {
    std::memcpy(rgb.data() + std::size_t(row) * row_bytes,
                bottom_up_.data() + std::size_t(options_.height - 1 - row) * row_bytes, row_bytes);
  }
}

}  // namespace ep::render
