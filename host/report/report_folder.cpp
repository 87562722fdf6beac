#include "host/report/report_folder.h"

#include <algorithm>
#include <string>
#include <vector>

#include "host/common/atomic_file.h"
#include "host/common/list_text.h"
#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "host/design/design_file.h"
#include "host/experiment/robustness.h"
#include "host/report/body_matrices.h"
#include "host/report/leg_drawing.h"
#include "host/report/robustness_figures.h"
#include "host/report/sweep_figures.h"
#include "host/sim/leg_geometry.h"
#include "host/sim/robot_model.h"
#include "host/train/training_run.h"

namespace ep::report {
namespace {

// Sweeps in `folder` itself, or in its subfolders and theirs (conditions of sweeps, e.g.
// DIR/paper/A and DIR/paper/C), in path order.
std::vector<std::filesystem::path> find_sweeps(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) {
    throw InputError("'" + folder.string() + "' is not a folder");
  }
  if (std::filesystem::exists(folder / experiment::kSweepFileName)) return {folder};
  std::vector<std::filesystem::path> sweeps;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_directory()) continue;
    if (std::filesystem::exists(entry.path() / experiment::kSweepFileName)) {
      sweeps.push_back(entry.path());
      continue;
    }
    for (const auto& inner : std::filesystem::directory_iterator(entry.path())) {
      if (inner.is_directory() &&
          std::filesystem::exists(inner.path() / experiment::kSweepFileName)) {
        sweeps.push_back(inner.path());
      }
    }
  }
  if (sweeps.empty() && !std::filesystem::exists(folder / "robustness.json")) {
    throw InputError("'" + folder.string() +
                     "' holds no sweep (no sweep.json in it or in its subfolders) and no "
                     "robustness.json");
  }
  std::sort(sweeps.begin(), sweeps.end());
  return sweeps;
}

// The single-neuron embodied run with the best distance on unseen seeds, if any was evaluated.
const experiment::RunResult* best_single_neuron(const std::vector<ExperimentSection>& sections,
                                                std::filesystem::path& folder) {
  const experiment::RunResult* best = nullptr;
  for (const ExperimentSection& section : sections) {
    const experiment::SweepPlan& plan = section.results.setup.plan;
    for (const experiment::RunResult& run : section.results.runs) {
      const experiment::SweepGroup& group = plan.groups[std::size_t(run.planned.group)];
      if (group.kind != ControllerKind::embodied || group.hidden_sizes != std::vector<int>{1} ||
          !run.evaluation) {
        continue;
      }
      if (!best || run.evaluation->mean_distance_m > best->evaluation->mean_distance_m) {
        best = &run;
        folder = section.results.folder / "runs" / run.planned.name;
      }
    }
  }
  return best;
}

// One experiment's section from its loaded sweep: statistics per size and training curves.
// `label`: see ExperimentSection.
ExperimentSection experiment_section(experiment::SweepResults results, const std::string& label,
                                     double& success_distance_m) {
  ExperimentSection section;
  section.label = label;
  section.results = std::move(results);
  section.groups = experiment::group_statistics(section.results);
  const bool embodied =
      section.results.setup.plan.experiment == experiment::Experiment::embodied_sizes;
  const std::string suffix = label.empty() ? "" : " (" + label + ")";
  section.heading = (embodied ? "Experiment A: embodied controllers, one hidden layer"
                              : "Experiment C: conventional controllers, two hidden layers") +
                    suffix;
  success_distance_m = section.results.setup.base_config.reward.success_distance_m;
  section.curves_svg = training_curves_svg(
      section.groups,
      (embodied ? "A: embodied, N = hidden neurons" : "C: conventional, N = [n1, n2]") + suffix,
      success_distance_m);
  return section;
}

// The sections of the sweeps in `folder`. When two sweeps of one experiment are in it (a folder
// of conditions), every sweep is labelled by its path, a condition's lone A sweep too.
std::vector<ExperimentSection> experiment_sections(const std::filesystem::path& folder,
                                                   double& success_distance_m) {
  std::vector<experiment::SweepResults> loaded;
  for (const std::filesystem::path& sweep : find_sweeps(folder)) {
    loaded.push_back(experiment::load_sweep_results(sweep));
  }
  const auto same_experiment = [&loaded](const experiment::SweepResults& results) {
    return std::count_if(loaded.begin(), loaded.end(), [&results](const auto& other) {
      return other.setup.plan.experiment == results.setup.plan.experiment;
    });
  };
  const bool conditions = std::any_of(loaded.begin(), loaded.end(), [&](const auto& results) {
    return same_experiment(results) > 1;
  });
  std::vector<ExperimentSection> sections;
  for (experiment::SweepResults& results : loaded) {
    const std::string label =
        conditions ? results.folder.lexically_relative(folder).generic_string() : "";
    sections.push_back(experiment_section(std::move(results), label, success_distance_m));
  }
  return sections;
}

// Experiment B: the best single-neuron design's body, drawn; none when there is no such design.
std::optional<BodySection> body_section(const std::vector<ExperimentSection>& experiments,
                                        const std::filesystem::path& folder,
                                        std::optional<std::filesystem::path>& design_path) {
  std::filesystem::path best_folder;
  const experiment::RunResult* best = best_single_neuron(experiments, best_folder);
  if (!best) return std::nullopt;
  const std::filesystem::path path = best_folder / train::kBestDesignFileName;
  const DesignFile design = load_design_file(path);
  if (!design.design.body) return std::nullopt;
  BodySection body;
  body.design_label = best_folder.lexically_relative(folder).string();
  body.mean_distance_m = best->evaluation->mean_distance_m;
  body.success_rate = best->evaluation->success_rate;
  body.matrices_text = body_matrices_text(*design.design.body);
  const RobotModel robot = RobotModel::load(design.model_path, design.config);
  body.leg_svg = leg_drawing_svg(leg_geometry(robot, 0), *design.design.body,
                                 "Single-neuron co-design: " + body.design_label);
  design_path = path;
  return body;
}

// The folder's robustness study (ep robustness --out), with its figures.
std::optional<RobustnessSection> robustness_section(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / "robustness.json";
  if (!std::filesystem::exists(path)) return std::nullopt;
  const nlohmann::json document = read_json_file(path);
  RobustnessSection section;
  section.result = experiment::robustness_from_json(document);
  section.design = document.value("design", "");
  section.command = document.value("command", "");
  for (const experiment::ParameterSweep& sweep : section.result.parameters) {
    section.figures_svg.push_back(parameter_sweep_svg(sweep, section.result.success_distance_m));
  }
  return section;
}

// "Embodied Perceptron: experiments A and C", "...: experiment C and a robustness study": what
// the page holds (A: embodied sizes, B: the single-neuron body, C: conventional sizes).
std::string report_title(const ReportInput& input) {
  const auto holds = [&input](experiment::Experiment kind) {
    return std::any_of(input.experiments.begin(), input.experiments.end(),
                       [kind](const ExperimentSection& section) {
                         return section.results.setup.plan.experiment == kind;
                       });
  };
  std::vector<std::string> letters;
  if (holds(experiment::Experiment::embodied_sizes)) letters.push_back("A");
  if (input.body) letters.push_back("B");
  if (holds(experiment::Experiment::conventional_sizes)) letters.push_back("C");
  std::string parts;
  if (!letters.empty()) {
    parts = (letters.size() == 1 ? "experiment " : "experiments ") + list_text(letters);
  }
  if (input.robustness) parts += parts.empty() ? "a robustness study" : " and a robustness study";
  return "Embodied Perceptron: " + parts;
}

}  // namespace

ReportFolder read_report_folder(const std::filesystem::path& folder) {
  ReportFolder contents;
  ReportInput& input = contents.input;
  input.command = "ep report " + folder.string();
  input.experiments = experiment_sections(folder, input.success_distance_m);
  for (const ExperimentSection& section : input.experiments) {
    input.control_steps.push_back(section.results.setup.base_config.episode.control_steps);
  }
  std::sort(input.control_steps.begin(), input.control_steps.end());
  input.control_steps.erase(std::unique(input.control_steps.begin(), input.control_steps.end()),
                            input.control_steps.end());
  std::vector<NamedStatistics> named;
  for (const ExperimentSection& section : input.experiments) {
    const bool embodied =
        section.results.setup.plan.experiment == experiment::Experiment::embodied_sizes;
    named.push_back({section.label.empty()
                         ? (embodied ? "A: embodied" : "C: conventional")
                         : section.label + (embodied ? ", embodied" : ", conventional"),
                     section.groups});
  }
  if (!named.empty()) {
    input.summary_svg = size_summary_svg(named, input.success_distance_m);
    input.distance_by_size_svg = distance_by_size_svg(named, input.success_distance_m);
  }
  input.body = body_section(input.experiments, folder, contents.body_design_path);
  input.robustness = robustness_section(folder);
  if (input.robustness && input.experiments.empty()) {
    input.success_distance_m = input.robustness->result.success_distance_m;
  }
  input.title = report_title(input);
  return contents;
}

void write_report_figures(const ReportInput& input, const std::filesystem::path& figures) {
  std::error_code error;
  std::filesystem::create_directories(figures, error);
  if (error) throw InputError("cannot create '" + figures.string() + "': " + error.message());
  for (const ExperimentSection& section : input.experiments) {
    write_file_atomically(figures / curves_file_name(section), section.curves_svg);
  }
  if (!input.summary_svg.empty())
    write_file_atomically(figures / "size_summary.svg", input.summary_svg);
  if (!input.distance_by_size_svg.empty()) {
    write_file_atomically(figures / "distance_by_size.svg", input.distance_by_size_svg);
  }
  if (input.body) write_file_atomically(figures / "leg_single_neuron.svg", input.body->leg_svg);
  if (input.robustness) {
    const RobustnessSection& robustness = *input.robustness;
    for (std::size_t index = 0; index < robustness.result.parameters.size(); ++index) {
      write_file_atomically(
          figures / parameter_sweep_file_name(robustness.result.parameters[index]),
          robustness.figures_svg[index]);
    }
  }
}

}  // namespace ep::report
