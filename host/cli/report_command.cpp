// `ep report DIR`: DIR/report.html and DIR/figures/ from one sweep folder, or from a folder
// whose subfolders are sweeps (e.g. the A and C sweeps of one protocol), side by side.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "host/config/command_line.h"
#include "host/cli/commands.h"
#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "host/design/design_file.h"
#include "host/render/episode_video.h"
#include "host/report/body_matrices.h"
#include "host/report/html_report.h"
#include "host/report/markdown_report.h"
#include "host/report/robustness_figures.h"
#include "host/report/leg_drawing.h"
#include "host/report/sweep_figures.h"
#include "host/sim/leg_geometry.h"
#include "host/train/training_run.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    flag_option("no-gif", "Do not render the GIF of the best single-neuron design walking."),
};

constexpr CommandSpec kCommand{
    "report",
    "Usage: ep report DIR [--no-gif]\n\n"
    "Writes DIR/report.html, one self-contained page, and its figures as SVG in\n"
    "DIR/figures/: training curves per network size (the paper's Fig. 3 and 5), the size\n"
    "summary, the best single-neuron design's R and K (Eq. 21), its leg drawing (Fig. 6)\n"
    "and a GIF of it walking; and where DIR has a robustness.json (ep robustness --out),\n"
    "the robustness table and figures. DIR is a sweep folder (ep sweep --out), a folder of\n"
    "sweeps, a folder of such folders (one per condition: sweeps of one experiment are then\n"
    "labelled by their paths and drawn side by side), or a robustness folder.\n",
    kOptions, false, 1, "one folder"};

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

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

// The single-neuron embodied run with the best distance on unseen seeds, if any was evaluated.
const experiment::RunResult* best_single_neuron(
    const std::vector<report::ExperimentSection>& sections, std::filesystem::path& folder) {
  const experiment::RunResult* best = nullptr;
  for (const report::ExperimentSection& section : sections) {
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
report::ExperimentSection experiment_section(experiment::SweepResults results,
                                             const std::string& label, double& success_distance_m) {
  report::ExperimentSection section;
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
  section.curves_svg = report::training_curves_svg(
      section.groups,
      (embodied ? "A: embodied, N = hidden neurons" : "C: conventional, N = [n1, n2]") + suffix,
      success_distance_m);
  return section;
}

// The sections of the sweeps in `folder`. When two sweeps of one experiment are in it (a folder
// of conditions), every sweep is labelled by its path, a condition's lone A sweep too.
std::vector<report::ExperimentSection> experiment_sections(const std::filesystem::path& folder,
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
  std::vector<report::ExperimentSection> sections;
  for (experiment::SweepResults& results : loaded) {
    const std::string label =
        conditions ? results.folder.lexically_relative(folder).generic_string() : "";
    sections.push_back(experiment_section(std::move(results), label, success_distance_m));
  }
  return sections;
}

// The figures of the sections and of the summary into `figures`.
void write_figures(const report::ReportInput& input, const std::filesystem::path& figures) {
  std::error_code error;
  std::filesystem::create_directories(figures, error);
  if (error) throw InputError("cannot create '" + figures.string() + "': " + error.message());
  for (const report::ExperimentSection& section : input.experiments) {
    write_file_atomically(figures / report::curves_file_name(section), section.curves_svg);
  }
  if (!input.summary_svg.empty()) write_file_atomically(figures / "size_summary.svg", input.summary_svg);
  if (!input.distance_by_size_svg.empty()) {
    write_file_atomically(figures / "distance_by_size.svg", input.distance_by_size_svg);
  }
}

// Experiment B: the best single-neuron design's body, drawn, and (unless --no-gif) a clip of
// it walking; nullopt when there is no such design.
std::optional<report::BodySection> body_section(const report::ReportInput& input,
                                                const std::filesystem::path& folder,
                                                const std::filesystem::path& figures,
                                                bool with_gif) {
  std::filesystem::path best_folder;
  const experiment::RunResult* best = best_single_neuron(input.experiments, best_folder);
  if (!best) return std::nullopt;
  const DesignFile design = load_design_file(best_folder / train::kBestDesignFileName);
  if (!design.design.body) return std::nullopt;
  report::BodySection body;
  body.design_label = best_folder.lexically_relative(folder).string();
  body.mean_distance_m = best->evaluation->mean_distance_m;
  body.success_rate = best->evaluation->success_rate;
  body.matrices_text = report::body_matrices_text(*design.design.body);
  const RobotModel robot = RobotModel::load(design.model_path, design.config);
  body.leg_svg = report::leg_drawing_svg(leg_geometry(robot, 0), *design.design.body,
                                         "Single-neuron co-design: " + body.design_label);
  write_file_atomically(figures / "leg_single_neuron.svg", body.leg_svg);
  if (!with_gif) return body;
  render::ClipOptions clip;
  clip.render.width = 320;
  clip.render.height = 240;
  clip.frames_per_s = 12.5;
  clip.duration_s = 10;
  const std::filesystem::path gif = figures / "single_neuron_walking.gif";
  // Without a GIF the page is still worth having; say why it is missing.
  try {
    render::render_episode_clip(robot, design.config, design.design,
                                experiment::kFirstEvaluationSeed, gif, clip);
    body.gif = read_bytes(gif);
  } catch (const InputError& failure) {
    std::fprintf(stderr, "ep report: warning: no GIF of the design walking: %s\n", failure.what());
  }
  return body;
}

// The folder's robustness study (ep robustness --out), its figures into `figures`.
std::optional<report::RobustnessSection> robustness_section(const std::filesystem::path& folder,
                                                            const std::filesystem::path& figures) {
  const std::filesystem::path path = folder / "robustness.json";
  if (!std::filesystem::exists(path)) return std::nullopt;
  const nlohmann::json document = read_json_file(path);
  report::RobustnessSection section;
  section.result = experiment::robustness_from_json(document);
  section.design = document.value("design", "");
  section.command = document.value("command", "");
  for (const experiment::ParameterSweep& sweep : section.result.parameters) {
    section.figures_svg.push_back(
        report::parameter_sweep_svg(sweep, section.result.success_distance_m));
    write_file_atomically(figures / report::parameter_sweep_file_name(sweep),
                          section.figures_svg.back());
  }
  return section;
}

}  // namespace

int run_report(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path folder = parsed.positional[0];
  report::ReportInput input;
  input.title = "Embodied Perceptron: experiments A, B and C";
  input.command = "ep report " + folder.string();
  input.experiments = experiment_sections(folder, input.success_distance_m);
  std::vector<report::NamedStatistics> named;
  for (const report::ExperimentSection& section : input.experiments) {
    const bool embodied =
        section.results.setup.plan.experiment == experiment::Experiment::embodied_sizes;
    named.push_back({section.label.empty()
                         ? (embodied ? "A: embodied" : "C: conventional")
                         : section.label + (embodied ? ", embodied" : ", conventional"),
                     section.groups});
  }
  if (!named.empty()) {
    input.summary_svg = report::size_summary_svg(named, input.success_distance_m);
    input.distance_by_size_svg = report::distance_by_size_svg(named, input.success_distance_m);
  }
  const std::filesystem::path figures = folder / "figures";
  write_figures(input, figures);
  input.body = body_section(input, folder, figures, !parsed.has_flag("no-gif"));
  input.robustness = robustness_section(folder, figures);
  const std::filesystem::path page = folder / "report.html";
  write_file_atomically(page, report::report_html(input));
  write_file_atomically(folder / "summary.md", report::report_markdown(input, "figures"));
  std::printf("wrote %s and summary.md (%zu sweep%s%s; figures in %s)\n", page.string().c_str(),
              input.experiments.size(), input.experiments.size() == 1 ? "" : "s",
              input.robustness ? ", a robustness study" : "", figures.string().c_str());
  return 0;
}

}  // namespace ep::cli
