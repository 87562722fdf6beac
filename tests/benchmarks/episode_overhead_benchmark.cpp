// Cost of an episode with the body network and a 1-neuron controller, against a bare loop of
// mj_step on the same model and the same physics steps (target: overhead <= 5%).
//
// "The same physics steps": the bare loop replays the torques the episode applied, step by
// step, from the episode's initial state, so both integrate the identical trajectory (the
// program checks that they end bit-identically) and the difference is what the episode adds:
// observation, controller, body network, actuator envelope, reward bookkeeping, fall checks.
//
// Prints, after Google Benchmark's table, the ratio of the two median times per episode.
// Flags: Google Benchmark's own, plus --repetitions=N (default 15). Repetitions of the two
// benchmarks are randomly interleaved.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/sim/episode_runner.h"
#include "host/sim/robot_model.h"
#include "tests/support/benchmark_flags.h"
#include "tests/support/paths.h"

namespace {

struct Fixture {
  ep::RunConfig config = ep::default_run_config();
  ep::RobotModel robot = ep::RobotModel::load(ep::test::model_path(), config);
  ep::Design design = ep::load_design_file(ep::test::hand_made_design_path()).design;
  ep::EpisodeRecording recording;
  ep::EpisodeResult result;

  Fixture() {
    ep::EpisodeRunner runner(robot, config);
    result = runner.run(design, 0, &recording);
  }

  // True when the bare replay ends where the episode did, to the bit.
  bool replay_matches_episode() const {
    ep::DataHandle data(mj_makeData(&robot.physics_model()));
    const double distance_m =
        replay(*data) - recording.initial_qpos[std::size_t(robot.root_qpos_address())];
    return std::memcmp(&distance_m, &result.distance_m, sizeof(double)) == 0;
  }

  // The bare loop: initial state, then per physics step copy the recorded torques and mj_step.
  double replay(mjData& data) const {
    const mjModel& model = robot.physics_model();
    mj_resetData(&model, &data);
    std::copy(recording.initial_qpos.begin(), recording.initial_qpos.end(), data.qpos);
    mj_forward(&model, &data);
    const auto& joints = robot.joints();
    for (const ep::JointArray& torque : recording.applied_torque_nm) {
      for (std::size_t joint = 0; joint < joints.size(); ++joint) {
        data.qfrc_applied[joints[joint].dof_address] = torque[joint];
      }
      mj_step(&model, &data);
    }
    return data.qpos[robot.root_qpos_address()];
  }
};

Fixture& fixture() {
  static Fixture instance;
  return instance;
}

void BM_BareMjStepLoop(benchmark::State& state) {
  Fixture& f = fixture();
  ep::DataHandle data(mj_makeData(&f.robot.physics_model()));
  for (auto _ : state) benchmark::DoNotOptimize(f.replay(*data));
  state.counters["physics_steps"] = double(f.recording.applied_torque_nm.size());
}
BENCHMARK(BM_BareMjStepLoop)->Unit(benchmark::kMillisecond);

void BM_EpisodeWithBodyNetworkAndSingleNeuron(benchmark::State& state) {
  Fixture& f = fixture();
  ep::EpisodeRunner runner(f.robot, f.config);
  for (auto _ : state) benchmark::DoNotOptimize(runner.run(f.design, 0).distance_m);
}
BENCHMARK(BM_EpisodeWithBodyNetworkAndSingleNeuron)->Unit(benchmark::kMillisecond);

// Collects each benchmark's per-repetition real time per iteration (in the benchmark's unit,
// milliseconds here) while printing as usual.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        seconds_[run.run_name.function_name].push_back(run.GetAdjustedRealTime());
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  double median(const std::string& name) const { return quantile(name, 0.5); }
  double minimum(const std::string& name) const { return quantile(name, 0.0); }

  double quantile(const std::string& name, double fraction) const {
    const auto found = seconds_.find(name);
    if (found == seconds_.end() || found->second.empty()) return 0.0;
    std::vector<double> values = found->second;
    std::sort(values.begin(), values.end());
    return values[std::size_t(fraction * double(values.size() - 1) + 0.5)];
  }

 private:
  std::map<std::string, std::vector<double>> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 15;
  std::vector<char*> arguments;
  for (int index = 0; index < argc; ++index) {
    if (const auto value = ep::test::flag_value(argv[index], "repetitions")) {
      repetitions = ep::test::integer_flag(*value, "repetitions", 1);
    } else {
      arguments.push_back(argv[index]);
    }
  }
  std::string repetition_flag = "--benchmark_repetitions=" + std::to_string(repetitions);
  arguments.push_back(repetition_flag.data());
  // Interleave the two benchmarks' repetitions so that drifts in machine load hit both alike.
  std::string interleave_flag = "--benchmark_enable_random_interleaving=true";
  arguments.push_back(interleave_flag.data());
  int count = int(arguments.size());
  benchmark::Initialize(&count, arguments.data());

  const Fixture& f = fixture();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const char* kBare = "BM_BareMjStepLoop";
  const char* kEpisode = "BM_EpisodeWithBodyNetworkAndSingleNeuron";
  const double bare = reporter.median(kBare);
  const double episode = reporter.median(kEpisode);

  std::printf(
      "\nepisode: hand-made single-neuron design, seed 0, %d control steps, %zu physics "
      "steps of %.4f s, walked %.3f m\n",
      f.result.steps, f.recording.applied_torque_nm.size(), f.config.episode.physics_step_s,
      f.result.distance_m);
  std::printf("bare replay ends bit-identical to the episode: %s\n",
              f.replay_matches_episode() ? "yes" : "NO");
  if (bare > 0.0 && episode > 0.0) {
    std::printf("median per episode: bare mj_step loop %.2f ms, episode %.2f ms\n", bare, episode);
    std::printf("fastest per episode: bare mj_step loop %.2f ms, episode %.2f ms\n",
                reporter.minimum(kBare), reporter.minimum(kEpisode));
    std::printf(
        "overhead ratio (episode / bare mj_step loop) = %.4f by medians, %.4f by "
        "fastest runs (target <= 1.05)\n",
        episode / bare, reporter.minimum(kEpisode) / reporter.minimum(kBare));
  }
  benchmark::Shutdown();
  return 0;
}
