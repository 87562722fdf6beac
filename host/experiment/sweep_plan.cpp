#include "host/experiment/sweep_plan.h"

#include <algorithm>

#include "host/common/input_error.h"
#include "host/design/design.h"

namespace ep::experiment {
namespace {

// Hidden widths of both experiments (the paper's Fig. 3 and Fig. 5).
constexpr int kWidths[] = {1, 2, 4, 8, 16, 32};

std::string run_name(const SweepGroup& group, std::uint64_t seed) {
  std::string sizes;
  for (std::size_t index = 0; index < group.hidden_sizes.size(); ++index) {
    sizes += (index ? "x" : "") + std::to_string(group.hidden_sizes[index]);
  }
  return std::string(controller_kind_name(group.kind)) + "_" + sizes + "_seed" +
         std::to_string(seed);
}

}  // namespace

ProtocolSize protocol_size(Protocol protocol) {
  // Reduced: 3 seeds give a spread over seeds. A generation takes about 6 s on 2 cores at the
  // default settings, so 30 iterations fit the 36 runs of A and C into about two hours
  // (docs/experiments.md records the measured time).
  return protocol == Protocol::full ? ProtocolSize{10, 1000} : ProtocolSize{3, 30};
}

std::string_view experiment_letter(Experiment experiment) {
  return experiment == Experiment::embodied_sizes ? "A" : "C";
}

std::string_view protocol_name(Protocol protocol) {
  return protocol == Protocol::full ? "full" : "reduced";
}

Experiment parse_experiment(std::string_view text) {
  if (text == "A") return Experiment::embodied_sizes;
  if (text == "C") return Experiment::conventional_sizes;
  throw InputError("--experiment expects A (embodied sizes) or C (conventional sizes), got '" +
                   std::string(text) + "'");
}

Protocol parse_protocol(std::string_view text) {
  if (text == "reduced") return Protocol::reduced;
  if (text == "full") return Protocol::full;
  throw InputError("--protocol expects reduced or full, got '" + std::string(text) + "'");
}

SweepPlan make_sweep_plan(Experiment experiment, Protocol protocol, int seeds, int iterations,
                          std::span<const int> widths) {
  if (widths.empty()) widths = kWidths;
  for (std::size_t index = 0; index < widths.size(); ++index) {
    if (widths[index] < 1 || widths[index] > kMaxSweepWidth ||
        (index > 0 && widths[index] <= widths[index - 1])) {
      throw InputError("hidden widths of a sweep must increase from 1 to " +
                       std::to_string(kMaxSweepWidth) + ", got " + std::to_string(widths[index]) +
                       (index > 0 ? " after " + std::to_string(widths[index - 1]) : ""));
    }
  }
  const ProtocolSize size = protocol_size(protocol);
  SweepPlan plan{experiment,
                 protocol,
                 seeds > 0 ? seeds : size.seeds,
                 iterations > 0 ? iterations : size.iterations,
                 {},
                 {}};
  for (int width : widths) {
    SweepGroup group;
    if (experiment == Experiment::embodied_sizes) {
      group.kind = ControllerKind::embodied;
      group.hidden_sizes = {width};
    } else {
      group.kind = ControllerKind::conventional;
      group.hidden_sizes = {width, width};
    }
    group.label = hidden_sizes_text(group.hidden_sizes);
    plan.groups.push_back(std::move(group));
  }
  for (std::size_t group = 0; group < plan.groups.size(); ++group) {
    for (int seed = 1; seed <= plan.seeds; ++seed) {
      plan.runs.push_back(
          {run_name(plan.groups[group], std::uint64_t(seed)), int(group), std::uint64_t(seed)});
    }
  }
  return plan;
}

RunConfig planned_run_config(const SweepPlan& plan, const PlannedRun& run, const RunConfig& base) {
  RunConfig config = base;
  const SweepGroup& group = plan.groups[std::size_t(run.group)];
  config.controller.kind = group.kind;
  config.controller.hidden_sizes = group.hidden_sizes;
  config.train.iterations = plan.iterations;
  return config;
}

nlohmann::json sweep_plan_json(const SweepPlan& plan) {
  nlohmann::json groups = nlohmann::json::array();
  for (const SweepGroup& group : plan.groups) {
    groups.push_back({{"label", group.label},
                      {"controller_kind", controller_kind_name(group.kind)},
                      {"hidden_sizes", group.hidden_sizes}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const PlannedRun& run : plan.runs) {
    runs.push_back({{"name", run.name}, {"group", run.group}, {"seed", run.seed}});
  }
  return {{"experiment", experiment_letter(plan.experiment)},
          {"protocol", protocol_name(plan.protocol)},
          {"seed_count", plan.seeds},
          {"iterations", plan.iterations},
          {"groups", groups},
          {"runs", runs}};
}

SweepPlan sweep_plan_from_json(const nlohmann::json& json, const std::string& where) {
  try {
    SweepPlan plan{parse_experiment(json.at("experiment").get<std::string>()),
                   parse_protocol(json.at("protocol").get<std::string>()),
                   // Sweeps written before the keys said what they hold: "seeds", "controller".
                   json.value("seed_count", json.value("seeds", 0)),
                   json.at("iterations").get<int>(),
                   {},
                   {}};
    for (const nlohmann::json& group : json.at("groups")) {
      const std::string kind = group.contains("controller_kind")
                                   ? group.at("controller_kind").get<std::string>()
                                   : group.at("controller").get<std::string>();
      if (kind != "embodied" && kind != "conventional") {
        throw InputError(where + ": unknown controller '" + kind + "'");
      }
      std::vector<int> hidden_sizes = group.at("hidden_sizes").get<std::vector<int>>();
      if (hidden_sizes.empty() || std::any_of(hidden_sizes.begin(), hidden_sizes.end(),
                                              [](int width) { return width < 1; })) {
        throw InputError(where + ": group '" + group.at("label").get<std::string>() +
                         "' needs hidden widths of at least 1");
      }
      plan.groups.push_back(
          {group.at("label").get<std::string>(),
           kind == "embodied" ? ControllerKind::embodied : ControllerKind::conventional,
           std::move(hidden_sizes)});
    }
    for (const nlohmann::json& run : json.at("runs")) {
      const int group = run.at("group").get<int>();
      if (group < 0 || group >= int(plan.groups.size())) {
        throw InputError(where + ": run '" + run.at("name").get<std::string>() + "' names group " +
                         std::to_string(group) + ", which does not exist");
      }
      plan.runs.push_back(
          {run.at("name").get<std::string>(), group, run.at("seed").get<std::uint64_t>()});
    }
    return plan;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(where + ": not a sweep description (" + error.what() + ")");
  }
}

}  // namespace ep::experiment
