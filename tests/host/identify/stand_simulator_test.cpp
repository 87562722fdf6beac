// The identification's rollouts (host/identify/stand_simulator.h) are the stand episodes the
// episode runner computes: the same built robot, initial state and commands give the same joint
// angles bit for bit, so a fit to a recording fits the plant that made it.
#include "host/identify/stand_simulator.h"

#include <random>

#include <gtest/gtest.h>

#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/sim/episode_runner.h"
#include "tests/support/paths.h"

namespace ep::identify {
namespace {

// Commands fixed in advance, one per control period.
class ReplayedCommands final : public CommandSource {
 public:
  explicit ReplayedCommands(const std::vector<JointArray>& commands) : commands_(commands) {}
  void command(std::span<const double>, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override {
    commanded_torque_nm = commands_[next_++];
    active_force_n = {};
  }

 private:
  const std::vector<JointArray>& commands_;
  std::size_t next_ = 0;
};

TEST(StandSimulator, RollsOutExactlyTheStandEpisodeOfTheEpisodeRunner) {
  const DesignFile file = load_design_file(test::trained_design_path());
  RunConfig config = file.config;
  config.episode.control_steps = 300;
  const RobotModel stand = RobotModel::load(file.model_path, config, Mount::stand);
  RobotVariations variations = read_variations_file(test::default_variations_path());
  variations.quantize_sensing = false;  // the runner's own sensing plays no part here
  variations.latency_periods = {0, 0};
  std::mt19937_64 generator(35);
  std::uniform_real_distribution<double> torque(-4.0, 4.0);
  std::vector<JointArray> commands(std::size_t(config.episode.control_steps));
  for (JointArray& command : commands) {
    for (double& value : command) value = torque(generator);
  }
  StandSimulator simulator(stand, config, *file.design.body);
  for (const std::uint64_t seed : {3ull, 4ull}) {
    const BuiltRobot built = draw_robot(variations, stand, seed);
    EpisodeRunner runner(stand, config);
    ReplayedCommands source(commands);
    EpisodeRecording recording;
    runner.run(file.design, 1000 + seed, &recording, &source, &built);
    ASSERT_EQ(recording.steps.size(), commands.size());
    simulator.set_robot(built);
    const StepRecord& first = recording.steps.front();
    std::vector<JointArray> angles(commands.size());
    simulator.rollout(first.angle_rad, first.velocity_rad_s, commands, angles);
    for (std::size_t step = 0; step + 1 < commands.size(); ++step) {
      ASSERT_EQ(angles[step], recording.steps[step + 1].angle_rad) << "seed " << seed << " step "
                                                                   << step;
    }
  }
}

}  // namespace
}  // namespace ep::identify
