// Re-tuning a design's controller to one built robot (ep retune): the checks before the
// training run, the run's settings, and the judgement before and after, on robots drawn from
// the robot's variations file (each unseen posture its own robot, as ep eval --variations
// draws them) at the judging step. The training run itself is host/train/training_run.h's;
// the command line and the terminal are the CLI's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_summary.h"
#include "host/sim/robot_model.h"

namespace ep::retune {

// The judgement: this many unseen postures from this seed on, each on its own drawn robot.
inline constexpr int kJudgingEpisodes = 10;
inline constexpr std::uint64_t kFirstJudgingSeed = 1000;

// Throws InputError unless `file` is an embodied design with physical muscles (a body whose
// springs were built).
void require_built_springs(const DesignFile& file);

// Throws InputError, naming `robot_name`, when the design falls on the robot of the first
// judging posture within the first second (a robot this far from the spec cannot be re-tuned
// to; its measurements or identification are likely wrong). `config`: the design's settings.
void require_standing(const DesignFile& file, const RobotModel& robot, const RunConfig& config,
                      const RobotVariations& variations, const std::string& robot_name);

// The training run's settings: `config` with the controller alone trained from the design's
// (train.body fixed, train.initial_design the design file), plain CMA-ES from sigma 0.1 (an
// IPOP restart would return to the start and throw the progress away), `iterations`
// generations, on robots drawn from `robot_file`; then `settings` (the command line's), which
// win over these choices too (e.g. --train.restarts).
RunConfig retune_training_config(const RunConfig& config, const DesignFile& file,
                                 const std::filesystem::path& robot_file, int iterations,
                                 const std::vector<std::pair<std::string, std::string>>& settings);

struct Judgement {
  EpisodeSummary summary;
  std::vector<double> distances_m;  // per posture
};

// The robots of the judgement, one per unseen posture, drawn from `variations` by its seed.
std::vector<BuiltRobot> judging_robots(const RobotVariations& variations, const RobotModel& robot);

// `design` on `robots` (judging_robots), one unseen posture each, at `config`'s step.
Judgement judge(const Design& design, const RobotModel& robot, const RunConfig& config,
                const std::vector<BuiltRobot>& robots, int threads);

// The episode summary's fields and "distances_m".
nlohmann::json judgement_json(const Judgement& judgement);

}  // namespace ep::retune
