// The identification's proof on hidden robots, sim to sim (docs/identification.md): robots
// drawn from the shipped variations with seeds used nowhere else; for each, the firmware's core
// plays the stand plan on it against emulated drivers (tests/support/stand_bench.h), twice (the
// second time with 0.5 kg hung at each foot), its legs are weighed (to the gram), `ep identify`
// fits it from those recordings alone, `ep retune` re-tunes the shipped design to the identified
// robot, and the re-tuned design is judged on the robot's true parameters (10 unseen postures
// at 0.5 ms). Beside it: the shipped design without re-tune, and the re-tune on the true
// parameters (the best any identification can do), and whether the truth lies within the
// identification's reported uncertainty. Prints a line per robot and the summary;
// writes DIR/robot-N/result.json and DIR/summary.json. Resumable: a robot whose result exists is
// read back, and each step's outputs are kept.
//
// Usage: identification_benchmark --out DIR [--robots 20] [--first-seed 9100000]
//                                 [--retune-iterations 40] [--ep PATH] [--smoke]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "host/common/atomic_file.h"
#include "host/common/json_file.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/identification.h"
#include "host/identify/plan_design.h"
#include "host/identify/plan_file.h"
#include "tests/support/paths.h"
#include "tests/support/stand_bench.h"

namespace ep {
namespace {

using nlohmann::json;

struct Options {
  std::filesystem::path out;
  int robots = 20;
  std::uint64_t first_seed = 9'100'000;
  int retune_iterations = 40;
  std::string ep = EP_PROGRAM;
  bool smoke = false;  // a tiny run that exercises every step (ctest)
};

constexpr double kFootLoadKg = 0.5;
constexpr double kSuccessM = 15.0;

// Runs `command` with its output into `log` (or its stdout into `output` and its stderr into
// `log`); its exit status.
int run(const std::string& command, const std::filesystem::path& log,
        const std::filesystem::path& output = {}) {
  const std::string line =
      output.empty() ? command + " > " + log.string() + " 2>&1"
                     : command + " > " + output.string() + " 2> " + log.string();
  const int status = std::system(line.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// `ep eval DESIGN --variations ROBOT` on the 10 unseen postures at the judging step: how many
// walk past the success distance, and the distances.
json judge(const Options& options, const std::filesystem::path& design,
           const std::filesystem::path& robot, const std::filesystem::path& folder,
           const std::string& name) {
  const std::filesystem::path result = folder / (name + ".json");
  if (!std::filesystem::exists(result)) {
    const std::string steps = options.smoke ? " --episode.control_steps 100" : "";
    const int status = run(options.ep + " eval " + design.string() + " --variations " +
                               robot.string() + " --episodes 10 --seed 1000 --physics-step 0.0005" +
                               steps + " --json",
                           folder / (name + ".log"), result.string() + ".part");
    if (status != 0) throw std::runtime_error("ep eval failed: see " + (folder / (name + ".log")).string());
    std::filesystem::rename(result.string() + ".part", result);
  }
  const json eval = read_json_file(result);
  int walked = 0;
  json distances = json::array();
  for (const json& episode : eval.at("episodes")) {
    const double distance = episode.at("distance_m").get<double>();
    distances.push_back(distance);
    walked += !episode.at("fell").get<bool>() && distance > kSuccessM;
  }
  return {{"walked", walked}, {"distances_m", distances}};
}

// The hidden robot of benchmark seed `seed`: drawn from `drawn_from` on the floor model.
BuiltRobot hidden_robot(const RobotVariations& drawn_from, const RobotModel& floor,
                        std::uint64_t seed) {
  return draw_robot(drawn_from, floor, robot_seed(seed));
}

// The per-joint and per-motor quantities of an identification against the robot it fitted:
// the worst errors (the targets' measures), and how many identified quantities hold the truth
// within the estimate +- 3 reported standard deviations, the range robot.toml gives them
// (robot.toml clips it to the prior, which always holds the truth, so the clip changes no
// count): whether the reported uncertainty means what it says.
json score_identification(const json& identify, const BuiltRobot& truth) {
  double worst_torque = 0, worst_damping = 0, worst_armature = 0, worst_friction_nm = 0;
  double worst_error_sigmas = 0;
  int identified = 0, within_3_sigma = 0;
  for (const json& quantity : identify.at("quantities")) {
    if (!quantity.contains("estimate")) continue;
    const std::string name = quantity.at("name");
    const double estimate = quantity.at("estimate");
    for (std::size_t joint = 0; joint < 6; ++joint) {
      const std::string joint_name(robot::kActuatedJointNames[joint]);
      double true_value = 0;
      if (name == "motors." + joint_name + ".torque_scale") {
        true_value = truth.motor_torque_scale[joint];
        worst_torque = std::max(worst_torque, std::abs(estimate / true_value - 1.0));
      } else if (name == "joints." + joint_name + ".damping_scale") {
        true_value = truth.joint_damping_scale[joint];
        worst_damping = std::max(worst_damping, std::abs(estimate / true_value - 1.0));
      } else if (name == "joints." + joint_name + ".armature_scale") {
        true_value = truth.rotor_armature_scale[joint];
        worst_armature = std::max(worst_armature, std::abs(estimate / true_value - 1.0));
      } else if (name == "joints." + joint_name + ".coulomb_friction_nm") {
        true_value = truth.joint_coulomb_friction_nm[joint];
        worst_friction_nm = std::max(worst_friction_nm, std::abs(estimate - true_value));
      } else {
        continue;
      }
      if (!quantity.at("identified").get<bool>()) continue;
      const double uncertainty = std::max(quantity.at("uncertainty").get<double>(), 1e-300);
      const double error_sigmas = std::abs(estimate - true_value) / uncertainty;
      ++identified;
      within_3_sigma += error_sigmas <= 3.0;
      worst_error_sigmas = std::max(worst_error_sigmas, error_sigmas);
    }
  }
  return {{"worst_torque_error", worst_torque},
          {"worst_damping_error", worst_damping},
          {"worst_armature_error", worst_armature},
          {"worst_coulomb_error_nm", worst_friction_nm},
          {"identified_joint_quantities", identified},
          {"truth_within_3_sigma", within_3_sigma},
          {"worst_error_sigmas", worst_error_sigmas}};
}

json run_robot(const Options& options, int index, const DesignFile& file, const RobotModel& stand,
               const RobotModel& floor, const RobotVariations& prior,
               const calibration::CalibrationPlan& plan, const std::filesystem::path& plan_path) {
  const std::uint64_t seed = options.first_seed + std::uint64_t(index);
  const std::filesystem::path folder = options.out / ("robot-" + std::to_string(index));
  std::filesystem::create_directories(folder);
  const BuiltRobot truth = hidden_robot(prior, floor, seed);
  write_file_atomically(folder / "truth.toml", variations_toml(exact_variations(truth, floor)));

  // The stand: the plan, and the plan with a known mass at each foot.
  if (!std::filesystem::exists(folder / "loaded.log")) {
    test::record_stand_run(file.design, file.config, stand, truth, plan, folder / "stand.log", seed);
    BuiltRobot loaded = truth;
    loaded.foot_load_kg = kFootLoadKg;
    test::record_stand_run(file.design, file.config, stand, loaded, plan, folder / "loaded.log", seed);
  }
  // The legs weighed on a kitchen scale: to the gram.
  std::array<double, 2> leg_mass_kg{};
  for (int leg = 0; leg < 2; ++leg) {
    for (const char* link : {"thigh", "shank", "foot"}) {
      const int body = mj_name2id(&floor.model(), mjOBJ_BODY,
                                  (std::string(link) + (leg ? "_r" : "_l")).c_str());
      leg_mass_kg[std::size_t(leg)] +=
          floor.model().body_mass[body] * truth.link_mass_scale[std::size_t(body)];
    }
    leg_mass_kg[std::size_t(leg)] = std::round(leg_mass_kg[std::size_t(leg)] * 1000.0) / 1000.0;
  }
  char masses[64];
  std::snprintf(masses, sizeof masses, "%.3f,%.3f", leg_mass_kg[0], leg_mass_kg[1]);

  const std::filesystem::path identified = folder / "identified";
  double identify_s = 0;
  if (!std::filesystem::exists(identified / "identify.json")) {
    const auto start = std::chrono::steady_clock::now();
    const std::string prior_option = options.smoke ? " --variations " + (options.out / "prior.toml").string() : "";
    const int status =
        run(options.ep + " identify " + (folder / "stand.log").string() + " --design " +
                file.path.string() + " --plan " + plan_path.string() + " --loaded " +
                (folder / "loaded.log").string() + " --load-kg " + std::to_string(kFootLoadKg) +
                " --leg-mass-kg " + masses + prior_option + " --out " + identified.string(),
            folder / "identify.log");
    if (status != 0) throw std::runtime_error("ep identify failed: see " + (folder / "identify.log").string());
    identify_s = seconds_since(start);
  }
  const json identify = read_json_file(identified / "identify.json");
  if (identify_s == 0) identify_s = identify.at("wall_s").get<double>();

  // The re-tunes: to the identified robot, and to the truth (the best any identification does).
  const std::string retune_options =
      " --iterations " + std::to_string(options.retune_iterations) +
      (options.smoke ? " --episode.control_steps 100 --train.validation_episodes 1"
                       " --train.confirmation_episodes 0"
                     : "");
  json retune_s = json::object();
  for (const auto& [name, robot] :
       {std::pair<std::string, std::filesystem::path>{"retuned", identified / "robot.toml"},
        {"retuned_on_truth", folder / "truth.toml"}}) {
    if (std::filesystem::exists(folder / name / "retune.json")) continue;
    const auto start = std::chrono::steady_clock::now();
    const int status = run(options.ep + " retune " + file.path.string() + " --variations " +
                               robot.string() + " --out " + (folder / name).string() + retune_options,
                           folder / (name + ".log"));
    if (status != 0) throw std::runtime_error("ep retune failed: see " + (folder / (name + ".log")).string());
    retune_s[name] = seconds_since(start);
    write_file_atomically(folder / (name + "_wall.json"), json{{"wall_s", retune_s[name]}}.dump());
  }

  const json shipped = judge(options, file.path, folder / "truth.toml", folder, "judge_shipped");
  const json retuned = judge(options, folder / "retuned" / "best_design.json", folder / "truth.toml",
                             folder, "judge_retuned");
  const json best = judge(options, folder / "retuned_on_truth" / "best_design.json",
                          folder / "truth.toml", folder, "judge_retuned_on_truth");

  JointArray centre{};
  for (std::size_t joint = 0; joint < 6; ++joint) centre[joint] = double(plan.centre_rad[joint]);
  const JointArray true_stiffness = identify::lumped_joint_stiffness(*file.design.body, truth, centre);
  double worst_stiffness = 0;
  for (std::size_t joint = 0; joint < 6; ++joint) {
    const double estimate = identify.at("lumped_stiffness")[joint].at("estimate");
    worst_stiffness = std::max(worst_stiffness, std::abs(estimate / true_stiffness[joint] - 1.0));
  }
  double retune_wall_s = 0;
  if (std::filesystem::exists(folder / "retuned_wall.json")) {
    retune_wall_s = read_json_file(folder / "retuned_wall.json").at("wall_s");
  }
  const json check = identify.at("check");
  json result = {
      {"robot", index},
      {"seed", seed},
      {"latency_true", truth.latency_periods},
      {"latency_identified", identify.at("latency_periods")},
      {"converged", identify.at("converged")},
      {"worst_stiffness_error", worst_stiffness},
      {"check_rms_ratio", check.at("identified_rms_rad").get<double>() /
                              std::max(check.at("nominal_rms_rad").get<double>(), 1e-12)},
      {"identify_wall_s", identify_s},
      {"retune_wall_s", retune_wall_s},
      {"shipped", shipped},
      {"retuned", retuned},
      {"retuned_on_truth", best}};
  result.update(score_identification(identify, truth));
  write_file_atomically(folder / "result.json", result.dump(2) + "\n");
  return result;
}

Options parse(int argc, char** argv) {
  Options options;
  for (int index = 1; index < argc; ++index) {
    const std::string argument = argv[index];
    auto value = [&]() -> std::string {
      if (index + 1 >= argc) throw std::runtime_error(argument + " needs a value");
      return argv[++index];
    };
    if (argument == "--out") options.out = value();
    else if (argument == "--robots") options.robots = std::stoi(value());
    else if (argument == "--first-seed") options.first_seed = std::stoull(value());
    else if (argument == "--retune-iterations") options.retune_iterations = std::stoi(value());
    else if (argument == "--ep") options.ep = value();
    else if (argument == "--smoke") options.smoke = true;
    else throw std::runtime_error("unknown argument " + argument);
  }
  if (options.out.empty()) throw std::runtime_error("--out DIR is required");
  return options;
}

}  // namespace
}  // namespace ep

int main(int argc, char** argv) {
  using namespace ep;
  try {
    Options options = parse(argc, argv);
    if (options.smoke) {
      // A fresh folder each time: the smoke run checks every step, not a stored result.
      std::filesystem::remove_all(options.out);
      options.robots = 1;
      options.retune_iterations = 1;
    }
    std::filesystem::create_directories(options.out);
    const DesignFile file = load_design_file(test::trained_design_path());
    const RobotModel stand = RobotModel::load(file.model_path, file.config, Mount::stand);
    const RobotModel floor = RobotModel::load(file.model_path, file.config);
    const RobotVariations prior = read_variations_file(test::default_variations_path());
    if (options.smoke) {
      // The smoke run identifies the damping alone: seconds, not minutes.
      write_file_atomically(options.out / "prior.toml",
                            "format = \"ep-variations\"\nversion = 1\n[joints]\ndamping_scale = "
                            "[0.5, 2.0]\n[sensing]\nquantize = true\n");
    }
    const RobotVariations drawn_from =
        options.smoke ? read_variations_file(options.out / "prior.toml") : prior;
    const std::filesystem::path plan_path = options.out / "plan.json";
    if (!std::filesystem::exists(plan_path)) {
      identify::PlanDesignOptions plan_options;
      if (options.smoke) {
        plan_options.check_robots = 0;
        plan_options.chirp_s = plan_options.together_s = plan_options.check_s = 2.0;
      }
      write_file_atomically(plan_path, identify::plan_file_text(
                                           identify::design_calibration_plan(
                                               file.design, stand, file.config, prior, plan_options)
                                               .plan));
    }
    const calibration::CalibrationPlan plan = identify::read_plan_file(plan_path);
    json results = json::array();
    int walked_shipped = 0, walked_retuned = 0, walked_best = 0, latency_exact = 0;
    int torque_ok = 0, damping_ok = 0, armature_ok = 0, friction_ok = 0, stiffness_ok = 0,
        check_ok = 0;
    double worst_identify_s = 0, worst_total_s = 0;
    int robots_scored = 0, quantities_identified = 0, quantities_within_3_sigma = 0;
    double worst_error_sigmas = 0;
    std::printf("robot seed      latency  torque  damping armature friction stiffness check  "
                "identify retune | all postures past 15 m: shipped retuned on-truth\n");
    for (int index = 0; index < options.robots; ++index) {
      const std::filesystem::path folder = options.out / ("robot-" + std::to_string(index));
      const std::filesystem::path saved = folder / "result.json";
      json result = std::filesystem::exists(saved)
                        ? read_json_file(saved)
                        : run_robot(options, index, file, stand, floor, drawn_from, plan,
                                    plan_path);
      // A result from before the uncertainty check: scored from the identification kept beside it.
      const std::filesystem::path identify_path = folder / "identified" / "identify.json";
      if (!result.contains("truth_within_3_sigma") && std::filesystem::exists(identify_path)) {
        const BuiltRobot truth =
            hidden_robot(drawn_from, floor, result.at("seed").get<std::uint64_t>());
        result.update(score_identification(read_json_file(identify_path), truth));
        write_file_atomically(saved, result.dump(2) + "\n");
      }
      if (result.contains("truth_within_3_sigma")) {
        ++robots_scored;
        quantities_identified += result["identified_joint_quantities"].get<int>();
        quantities_within_3_sigma += result["truth_within_3_sigma"].get<int>();
        worst_error_sigmas =
            std::max(worst_error_sigmas, result["worst_error_sigmas"].get<double>());
      }
      results.push_back(result);
      const bool shipped = result["shipped"]["walked"] == 10;
      const bool retuned = result["retuned"]["walked"] == 10;
      const bool best = result["retuned_on_truth"]["walked"] == 10;
      walked_shipped += shipped;
      walked_retuned += retuned;
      walked_best += best;
      latency_exact += result["latency_true"] == result["latency_identified"];
      torque_ok += result["worst_torque_error"].get<double>() <= 0.03;
      damping_ok += result["worst_damping_error"].get<double>() <= 0.15;
      armature_ok += result["worst_armature_error"].get<double>() <= 0.15;
      friction_ok += result["worst_coulomb_error_nm"].get<double>() <= 0.01;
      stiffness_ok += result["worst_stiffness_error"].get<double>() <= 0.03;
      check_ok += result["check_rms_ratio"].get<double>() <= 0.5;
      worst_identify_s = std::max(worst_identify_s, result["identify_wall_s"].get<double>());
      worst_total_s = std::max(worst_total_s, result["identify_wall_s"].get<double>() +
                                                  result["retune_wall_s"].get<double>());
      std::printf("%5d %-10llu %d/%d     %5.1f%%  %5.1f%%  %5.1f%%   %.4f   %5.1f%%   %.3f  %5.0f s  "
                  "%5.0f s | %2d %2d %2d\n",
                  index, static_cast<unsigned long long>(result["seed"].get<std::uint64_t>()),
                  result["latency_identified"].get<int>(), result["latency_true"].get<int>(),
                  100 * result["worst_torque_error"].get<double>(),
                  100 * result["worst_damping_error"].get<double>(),
                  100 * result["worst_armature_error"].get<double>(),
                  result["worst_coulomb_error_nm"].get<double>(),
                  100 * result["worst_stiffness_error"].get<double>(),
                  result["check_rms_ratio"].get<double>(), result["identify_wall_s"].get<double>(),
                  result["retune_wall_s"].get<double>(), result["shipped"]["walked"].get<int>(),
                  result["retuned"]["walked"].get<int>(),
                  result["retuned_on_truth"]["walked"].get<int>());
      std::fflush(stdout);
    }
    const int robots = int(results.size());
    const json summary = {
        {"robots", robots},
        {"walk_on_all_postures", {{"shipped", walked_shipped}, {"retuned", walked_retuned},
                                  {"retuned_on_truth", walked_best}}},
        {"latency_exact", latency_exact},
        {"torque_within_3_percent", torque_ok},
        {"damping_within_15_percent", damping_ok},
        {"armature_within_15_percent", armature_ok},
        {"coulomb_within_0_01_nm", friction_ok},
        {"lumped_stiffness_within_3_percent", stiffness_ok},
        {"check_error_at_most_half_the_models", check_ok},
        {"longest_identify_s", worst_identify_s},
        {"longest_identify_and_retune_s", worst_total_s},
        {"uncertainty", {{"robots", robots_scored},
                         {"identified_joint_quantities", quantities_identified},
                         {"truth_within_3_sigma", quantities_within_3_sigma},
                         {"worst_error_sigmas", worst_error_sigmas}}},
        {"results", results}};
    write_file_atomically(options.out / "summary.json", summary.dump(2) + "\n");
    std::printf("of %d robots: walk on all 10 postures: shipped %d, identified + re-tuned %d, "
                "re-tuned on the truth %d\n",
                robots, walked_shipped, walked_retuned, walked_best);
    std::printf("latency exact %d; torque per command within 3%% %d; damping within 15%% %d; "
                "armature within 15%% %d; friction within 0.01 N m %d; lumped stiffness within "
                "3%% %d; check error <= half the model's %d\n",
                latency_exact, torque_ok, damping_ok, armature_ok, friction_ok, stiffness_ok,
                check_ok);
    std::printf("longest ep identify %.0f s, longest identify + re-tune %.0f s\n",
                worst_identify_s, worst_total_s);
    std::printf("identified joint and motor quantities with the truth within 3 reported sigmas "
                "(robot.toml's range): %d of %d on %d robots; worst error %.1f sigmas\n",
                quantities_within_3_sigma, quantities_identified, robots_scored,
                worst_error_sigmas);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "identification_benchmark: ERROR OCCURRED: %s\n", error.what());
    return 1;
  }
}
