// ep-hil (also `ep hil`): the hardware-in-the-loop harness (docs/design.md 9). Plays the
// robot on a CAN interface with the simulator behind it, starts the unmodified firmware against
// it, runs a scenario and judges it; prints a summary or one JSON object.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/harness/hil_run.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "shared/util/exit_status.h"

namespace {

using ep::InputError;
using nlohmann::json;

constexpr const char* kUsage =
    "Usage: ep hil --design DESIGN.json --weights FILE.epw --can IFACE [--scenario FILE]\n"
    "              [--actuators FILE.json]\n"
    "              [--lockstep|--realtime] [--firmware PATH | --firmware-elsewhere]\n"
    "              [--out DIR] [--dds-domain N | --no-dds] [--frame-wait-ms N] [--json]\n\n"
    "Plays the robot on IFACE: MuJoCo with the design's physical muscle network behind six\n"
    "emulated MIT-protocol motor drivers. Starts the firmware (ep-firmware beside this program\n"
    "unless --firmware says otherwise) against it, walks the scenario's seeds, injects its\n"
    "faults, and checks: SAFE cause and latency, command limits, the firmware's commands\n"
    "against the fixed-point reference bit for bit (lockstep), its DDS telemetry against the\n"
    "bus, and the distance walked against the host's run of the same design and seeds.\n"
    "Exit status: 0 passed, 1 the scenario failed, 2 bad input or missing device, 70 internal\n"
    "error.\n";

using ep::cli::flag_option;
using ep::cli::integer_option;
using ep::cli::text_option;

constexpr ep::cli::OptionSpec kOptions[] = {
    text_option("design", "DESIGN.json",
                "The trained design (its body is the plant's muscle network)."),
    text_option("weights", "FILE.epw", "The weights the firmware runs (ep export)."),
    text_option("actuators", "FILE.json",
                "The drivers fitted to the robot (firmware/linux/deploy/actuators.json's format): "
                "the plant emulates them and the firmware is given the same (default: AK80-6 "
                "class)."),
    text_option("can", "IFACE", "The CAN interface to play the robot on.",
                ep::hil::kDefaultInterface),
    text_option("scenario", "FILE",
                "hil/scenarios/*.json (default: a nominal 5000-step walk from seed 1000)."),
    flag_option("lockstep", "The plant sends SYNC and steps one period per tick (the default)."),
    flag_option("realtime", "The firmware ticks on its timer; the plant runs in wall-clock time."),
    text_option("firmware", "PATH",
                "The firmware program (default: ep-firmware beside this program)."),
    flag_option("firmware-elsewhere",
                "Do not start the firmware: it runs elsewhere on the same bus."),
    text_option("out", "DIR", "Recordings, firmware logs, report.json (default hil-out/SCENARIO)."),
    integer_option("dds-domain", "N", "The firmware's telemetry domain.", 0,
                   ep::telemetry::kLargestDomain, ep::telemetry::kDefaultDomain),
    flag_option("no-dds", "No telemetry check (the firmware runs --no-dds)."),
    ep::cli::with_unit(
        integer_option("frame-wait-ms", "N", "Lockstep: how long a tick waits for the firmware.", 1,
                       60000, ep::hil::kDefaultFrameWaitMs),
        "ms"),
    text_option("tunnel", "SOCKET",
                "Reach IFACE in a VM through its tunnel (qemu's chardev socket; the firmware "
                "runs there, started by its agent ep-hil-guest). Default: $EP_HIL_TUNNEL, which "
                "hil/can_environment.sh --tunnel sets; none: IFACE is this host's."),
    flag_option("json", "Print one JSON object instead of the summary."),
};

constexpr ep::cli::CommandSpec kCommand{"hil", kUsage, kOptions, {}, 0};

std::filesystem::path default_firmware(const char* argv0) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path beside =
      (error ? std::filesystem::path(argv0) : self).parent_path() / "ep-firmware";
  return beside;
}

json seed_json(const ep::hil::SeedOutcome& seed) {
  json item = {{"seed", seed.seed},
               {"distance_m", seed.distance_m},
               {"host_distance_m", seed.host_distance_m},
               {"fell", seed.fell},
               {"control_steps", seed.control_steps},
               {"ticks", seed.ticks},
               {"frames_sent", seed.counters.frames_sent},
               {"frames_received", seed.counters.frames_received},
               {"frames_lost", seed.counters.frames_lost},
               {"wait_timeouts", seed.counters.wait_timeouts},
               {"foreign_frames", seed.counters.foreign_frames},
               {"max_command_nm", seed.counters.max_command_nm},
               {"command_rate_hz", seed.counters.command_rate_hz()},
               {"final_state", seed.final_state},
               {"safe_cause", seed.safe_cause.empty() ? json(nullptr) : json(seed.safe_cause)},
               {"firmware_exit_status", seed.firmware_exit_status},
               {"wall_s", seed.wall_s},
               {"simulated_s", seed.simulated_s},
               {"real_time_factor", seed.wall_s > 0 ? seed.simulated_s / seed.wall_s : 0.0},
               {"candump", seed.candump_path.string()},
               {"firmware_log", seed.firmware_log_path.string()},
               {"failures", seed.failures}};
  item["detectable_tick"] = seed.detectable_tick ? json(*seed.detectable_tick) : json(nullptr);
  item["safe_latency_ticks"] =
      seed.safe_latency_ticks ? json(*seed.safe_latency_ticks) : json(nullptr);
  if (seed.bit_exact) {
    item["bit_exact"] = {{"ticks_checked", seed.bit_exact->ticks_checked},
                         {"ticks_matching", seed.bit_exact->ticks_matching},
                         {"max_torque_difference_nm", seed.bit_exact->max_torque_difference_nm},
                         {"passed", seed.bit_exact->passed()}};
  }
  if (seed.release) {
    item["release"] = {{"passed", seed.release->passed()}, {"problem", seed.release->problem}};
  }
  if (seed.telemetry) {
    item["telemetry"] = {{"samples", seed.telemetry->samples},
                         {"run_samples_compared", seed.telemetry->run_samples_compared},
                         {"mismatches", seed.telemetry->mismatches},
                         {"passed", seed.telemetry->passed}};
    // What the firmware did not believe, as it counted.
    const ep::telemetry::NotBelievedCounts& counts = seed.telemetry->not_believed;
    item["firmware_not_believed"] = {{"ignored_frames", counts.ignored_frames},
                                     {"implausible_replies", counts.implausible_replies},
                                     {"duplicate_replies", counts.duplicate_replies},
                                     {"bad_sync_frames", counts.bad_sync_frames},
                                     {"early_syncs", counts.early_syncs},
                                     {"foreign_commands", counts.foreign_commands}};
  }
  if (!seed.second_node_path.empty()) {
    item["second_node"] = {{"frames_sent", seed.second_node_frames},
                           {"recording", seed.second_node_path.string()}};
  }
  return item;
}

// What the command line asks for.
struct Request {
  ep::hil::HilSetup setup;
  bool print_json = false;
};

// The command line -> the run's setup; nullopt after --help. Throws InputError.
std::optional<Request> parse_request(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  const std::optional<ep::cli::ParsedCommandLine> command_line =
      ep::cli::parse_command(kCommand, arguments);
  if (!command_line) return std::nullopt;
  const ep::cli::ParsedCommandLine& parsed = *command_line;
  if (parsed.has_flag("lockstep") && parsed.has_flag("realtime")) {
    throw InputError("--lockstep and --realtime exclude each other");
  }
  Request request;
  ep::hil::HilSetup& setup = request.setup;
  std::optional<std::filesystem::path> out_dir;
  std::optional<std::string> scenario_path;
  if (const std::string* value = parsed.value("design")) setup.design_path = *value;
  if (const std::string* value = parsed.value("weights")) setup.weights_path = *value;
  if (const std::string* value = parsed.value("actuators")) setup.actuators_path = *value;
  setup.interface = parsed.text("can");
  if (const std::string* value = parsed.value("scenario")) scenario_path = *value;
  setup.lockstep = !parsed.has_flag("realtime");
  setup.firmware_path = default_firmware(argv[0]);
  if (const std::string* value = parsed.value("firmware")) setup.firmware_path = *value;
  if (parsed.has_flag("firmware-elsewhere")) setup.firmware_path.clear();
  if (const std::string* value = parsed.value("out")) {
    ep::require_output_folder("--out", *value);
    out_dir = *value;
  }
  setup.dds_domain = int(parsed.integer("dds-domain"));
  if (parsed.has_flag("no-dds")) setup.dds_domain = -1;
  setup.frame_wait_ms = int(parsed.integer("frame-wait-ms"));
  if (const std::string* value = parsed.value("tunnel")) {
    setup.tunnel_socket = *value;
  } else if (const char* socket = std::getenv("EP_HIL_TUNNEL"); socket && *socket) {
    setup.tunnel_socket = socket;
  }
  request.print_json = parsed.has_flag("json");
  if (setup.design_path.empty()) throw InputError("--design DESIGN.json is required");
  if (setup.weights_path.empty()) throw InputError("--weights FILE.epw is required");
#ifndef EP_HAVE_DDS
  setup.dds_domain = -1;
#endif
  setup.scenario =
      scenario_path ? ep::hil::read_scenario_file(*scenario_path) : ep::hil::nominal_scenario();
  setup.out_dir = out_dir ? *out_dir : std::filesystem::path("hil-out") / setup.scenario.name;
  return request;
}

// The whole run as report.json holds it.
json report_json(const ep::hil::HilSetup& setup, const ep::hil::HilOutcome& outcome) {
  json report = {{"scenario", setup.scenario.name},
                 {"mode", setup.lockstep ? "lockstep" : "realtime"},
                 {"design", setup.design_path.string()},
                 {"weights_file", setup.weights_path.string()},
                 {"interface", setup.interface},
                 {"distance_m", outcome.distance_m},
                 {"host_distance_m", outcome.host_distance_m},
                 {"max_command_nm", outcome.max_command_nm},
                 {"torque_limit_nm", outcome.torque_limit_nm},
                 {"passed", outcome.passed},
                 {"failures", outcome.failures},
                 {"out_dir", setup.out_dir.string()}};
  // The fixed fields, from the last seed (one seed: that run), plus the totals.
  const ep::hil::SeedOutcome& last = outcome.seeds.back();
  report["final_state"] = last.final_state;
  report["safe_cause"] = last.safe_cause.empty() ? json(nullptr) : json(last.safe_cause);
  std::uint64_t ticks = 0, sent = 0, lost = 0;
  json seeds = json::array();
  for (const ep::hil::SeedOutcome& seed : outcome.seeds) {
    ticks += seed.ticks;
    sent += seed.counters.frames_sent;
    lost += seed.counters.frames_lost;
    seeds.push_back(seed_json(seed));
  }
  report["ticks"] = ticks;
  report["frames_sent"] = sent;
  report["frames_lost"] = lost;
  report["seeds"] = seeds;
  if (!outcome.robot.is_null()) report["robot"] = outcome.robot;
  return report;
}

void print_summary(const ep::hil::HilSetup& setup, const ep::hil::HilOutcome& outcome) {
  std::printf("scenario %s (%s) on %s, %zu seed(s)\n", setup.scenario.name.c_str(),
              setup.lockstep ? "lockstep" : "realtime", setup.interface.c_str(),
              outcome.seeds.size());
  for (const ep::hil::SeedOutcome& seed : outcome.seeds) {
    std::printf(
        "  seed %llu: walked %.3f m (host %.3f m) in %d steps, final %s%s%s, %llu "
        "ticks, %.1fx real time%s\n",
        (unsigned long long)seed.seed, seed.distance_m, seed.host_distance_m, seed.control_steps,
        seed.final_state.c_str(), seed.safe_cause.empty() ? "" : " cause ", seed.safe_cause.c_str(),
        (unsigned long long)seed.ticks, seed.wall_s > 0 ? seed.simulated_s / seed.wall_s : 0.0,
        seed.bit_exact ? (seed.bit_exact->passed() ? ", bit-exact" : ", NOT bit-exact") : "");
    if (!seed.second_node_path.empty()) {
      std::printf("    second node: %llu frames (%llu of them commands to the motors)\n",
                  (unsigned long long)seed.second_node_frames,
                  (unsigned long long)seed.counters.foreign_frames);
    }
  }
  std::printf("mean %.3f m (host %.3f m); max command %.2f N m (limit %.2f); %s\n",
              outcome.distance_m, outcome.host_distance_m, outcome.max_command_nm,
              outcome.torque_limit_nm, outcome.passed ? "PASSED" : "FAILED");
  for (const std::string& failure : outcome.failures) std::printf("  %s\n", failure.c_str());
  std::printf("artifacts in %s (report.json, candump logs, firmware logs)\n",
              setup.out_dir.string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::optional<Request> request = parse_request(argc, argv);
    if (!request) return ep::util::kExitDone;
    const ep::hil::HilSetup& setup = request->setup;
    const ep::hil::HilOutcome outcome = ep::hil::run_hil(setup);
    const json report = report_json(setup, outcome);
    ep::write_file_atomically(setup.out_dir / "report.json", report.dump(2) + "\n");
    if (request->print_json) {
      std::printf("%s\n", report.dump().c_str());
    } else {
      print_summary(setup, outcome);
    }
    return outcome.passed ? ep::util::kExitDone : ep::util::kExitFailed;
  } catch (const InputError& error) {
    std::fprintf(stderr, "ep hil: error: %s\n", error.what());
    return ep::util::kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ep hil: internal error: %s\n", error.what());
    return ep::util::kExitInternalError;
  }
}
