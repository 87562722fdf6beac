// The paper's experiments as grids of training runs (paper Sec. IV):
//   A: the embodied controller with one hidden layer of n in {1, 2, 4, 8, 16, 32} neurons;
//   C: the conventional controller with two hidden layers [n, n] for the same n.
// A protocol fixes seeds and iterations: "full" is the paper's 10 seeds x 1000 iterations,
// "reduced" is sized to finish both experiments on a 2-core machine in about two hours.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"

namespace ep::experiment {

enum class Experiment { embodied_sizes, conventional_sizes };  // the paper's A and C
enum class Protocol { reduced, full };

struct ProtocolSize {
  int seeds;
  int iterations;
};

// The seeds and iterations a protocol prescribes.
ProtocolSize protocol_size(Protocol protocol);

// "A" / "C" and "reduced" / "full", and their inverses (InputError for anything else).
std::string_view experiment_letter(Experiment experiment);
std::string_view protocol_name(Protocol protocol);
Experiment parse_experiment(std::string_view text);
Protocol parse_protocol(std::string_view text);

// One network size of an experiment: all its seeds share it.
struct SweepGroup {
  std::string label;  // the hidden widths as logs write them, "[1]" or "[16,16]"
  ControllerKind kind;
  std::vector<int> hidden_sizes;
};

struct PlannedRun {
  std::string
      name;   // folder name under runs/, e.g. "embodied_16_seed3", "conventional_16x16_seed1"
  int group;  // index into SweepPlan::groups
  std::uint64_t seed;
};

struct SweepPlan {
  Experiment experiment;
  Protocol protocol;
  int seeds;
  int iterations;
  std::vector<SweepGroup> groups;
  std::vector<PlannedRun> runs;  // group-major, seeds 1..seeds within a group
};

// The largest hidden width a plan may name (the paper's largest is 32).
constexpr int kMaxSweepWidth = 1024;

// The plan for an experiment; seeds/iterations override the protocol's when positive, and
// `widths` (neurons per hidden layer, increasing, 1..kMaxSweepWidth) the paper's 1..32 when not
// empty. InputError for widths out of order or range.
SweepPlan make_sweep_plan(Experiment experiment, Protocol protocol, int seeds, int iterations,
                          std::span<const int> widths = {});

// The run's config: `base` with the group's controller and the plan's iteration count.
RunConfig planned_run_config(const SweepPlan& plan, const PlannedRun& run, const RunConfig& base);

// {"experiment", "protocol", "seed_count", "iterations", "groups": [{"label", "controller_kind",
// "hidden_sizes"}], "runs": [{"name", "group", "seed"}]}, and the inverse (InputError naming
// `where` for anything malformed).
nlohmann::json sweep_plan_json(const SweepPlan& plan);
SweepPlan sweep_plan_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace ep::experiment
