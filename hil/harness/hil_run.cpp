#include "hil/harness/hil_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hil/bus/socketcan_bus.h"
#include "hil/harness/bench_drivers.h"
#include "hil/harness/firmware_process.h"
#include "hil/harness/guest_firmware.h"
#include "hil/harness/hil_judgement.h"
#include "hil/plant/bus_plant.h"
#include "host/common/candump_log.h"
#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_file.h"
#include "host/identify/stand_log.h"
#include "shared/calibration/plan_fit.h"
#include "host/weights/weights_file_reader.h"
#include "host/sim/design_model.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_runner.h"
#include "shared/fixed/actuators_fit.h"
#include "shared/fixed/scale_conversion.h"
#include "hil/tunnel/tunnel_bus.h"
#ifdef EP_HAVE_DDS
#include "hil/tunnel/tunnel_telemetry.h"
#include "host/telemetry/telemetry_subscriber.h"
#endif

namespace ep::hil {
namespace {

using Clock = std::chrono::steady_clock;

// What every seed's run shares: the motors the plant emulates, the plant's options, the
// actuators file that tells the firmware the same drivers, and the fixed-point weights the
// bit-exact check replays.
struct Bench {
  std::array<MotorSetup, kMotorCount> motors{};
  PlantOptions options;
  std::filesystem::path actuators_path;
  fixed::ControllerWeights weights;
  double period_s = 0;
  // The robot the plant is, when the scenario names one built differently from the model.
  std::optional<BuiltRobot> built;
  // The stand: the plan the firmware plays (its file, and as read).
  std::optional<std::filesystem::path> plan_path;
  std::optional<calibration::CalibrationPlan> plan;
};

double largest_torque_limit_nm(const fixed::ControllerWeights& weights) {
  double limit_nm = 0;
  for (const fixed::JointActuator& actuator : weights.actuators) {
    limit_nm = std::max(limit_nm, fixed::dequantize(actuator.torque_limit, weights.torque_scale));
  }
  return limit_nm;
}

// The drivers of the bench: the user's actuators file or the defaults, with the scenario's
// reply size. In real time the plant is not a real-time system: its state changes once per its
// own period, unsynchronized with the firmware's ticks, and on a general-purpose host (more so
// under qemu) it stalls for tens of ms now and then. The firmware it starts is told so: its
// watchdog and stuck-encoder checks get kRealTimeBenchThresholdTicks instead of the ones meant
// for real drivers, which answer within a millisecond. Lockstep keeps the real ones.
motor::ActuatorsConfig bench_actuators(const HilSetup& setup,
                                       const fixed::ControllerWeights& weights) {
  motor::ActuatorsConfig actuators =
      setup.actuators_path ? read_actuators_file(*setup.actuators_path) : motor::ActuatorsConfig{};
  if (setup.scenario.reply_bytes) actuators.reply_bytes = std::size_t(*setup.scenario.reply_bytes);
  if (!setup.lockstep) {
    actuators.feedback_timeout_ticks = kRealTimeBenchThresholdTicks;
    actuators.encoder_stuck_replies = kRealTimeBenchThresholdTicks;
    actuators.rejected_feedback_ticks = kRealTimeBenchThresholdTicks;
  } else {
    // Lockstep's SYNCs come as soon as the plant's tick is done, not once a real-time period:
    // the early-SYNC rule by time does not apply. A second producer is still caught by order
    // (a SYNC before the firmware's frames of its tick were on the bus).
    actuators.early_sync_fraction = 0.0;
  }
  for (const int bus : actuators.bus_of_joint) {
    if (bus != 0) {
      throw InputError("the HIL plays the robot on one bus: every bus_of_joint entry of the "
                       "actuators file must be 0");
    }
  }
  if (const fixed::ActuatorsFit fit = fixed::check_actuators_fit(weights, actuators); !fit.fits()) {
    std::array<char, 200> problem{};
    fixed::describe_actuators_fit(fit, problem);
    throw InputError(std::string("the actuators file's ") + problem.data());
  }
  return actuators;
}

PlantOptions plant_options(const HilSetup& setup, double period_s,
                           const motor::ActuatorsConfig& actuators) {
  PlantOptions options;
  options.lockstep = setup.lockstep;
  options.control_period_s = period_s;
  options.frame_wait_ms = setup.frame_wait_ms;
  options.actuators = actuators;
  return options;
}

// The firmware under test, started against the bench (here, or in the VM behind the tunnel);
// null when it runs elsewhere.
std::unique_ptr<FirmwareUnderTest> start_firmware(const HilSetup& setup, const Bench& bench,
                                                  tunnel::TunnelBus* tunnel,
                                                  const std::filesystem::path& log_path) {
  if (setup.firmware_path.empty()) return nullptr;
  std::vector<std::string> arguments = {
      "--weights", setup.weights_path.string(),       "--can",       setup.interface,
      "--tick",    setup.lockstep ? "sync" : "timer", "--actuators", bench.actuators_path.string()};
  if (setup.dds_domain >= 0) {
    arguments.insert(arguments.end(), {"--dds-domain", std::to_string(setup.dds_domain)});
  } else {
    arguments.push_back("--no-dds");
  }
  if (bench.plan_path) arguments.insert(arguments.end(), {"--calibrate", bench.plan_path->string()});
  if (tunnel) {
    return std::make_unique<GuestFirmware>(*tunnel, setup.firmware_path, arguments, log_path,
                                           setup.dds_domain);
  }
  return std::make_unique<FirmwareProcess>(setup.firmware_path, arguments, log_path);
}

// One seed's telemetry subscription: none in a build without DDS or with dds_domain < 0.
class SeedTelemetry {
 public:
  // Behind the tunnel the reader is the agent's, in the VM beside the firmware.
  SeedTelemetry([[maybe_unused]] int dds_domain, tunnel::TunnelBus* tunnel) : tunnel_(tunnel) {
#ifdef EP_HAVE_DDS
    if (dds_domain >= 0 && tunnel) {
      through_tunnel_ = true;
    } else if (dds_domain >= 0) {
      telemetry::SubscriberOptions options;
      options.domain = dds_domain;
      subscriber_ = std::make_unique<telemetry::TelemetrySubscriber>(options);
    }
#endif
  }

  // Whether the firmware's writer has been discovered (always, without a subscription).
  bool discovered() const {
#ifdef EP_HAVE_DDS
    if (through_tunnel_) return tunnel_->matched_writers() > 0;
    return subscriber_ ? subscriber_->matched_writers() > 0 : true;
#else
    return true;
#endif
  }

  // Everything the firmware published, checked against what the plant saw; nullopt without a
  // subscription.
  std::optional<TelemetryCheck> check(
      [[maybe_unused]] const BusPlant& plant,
      [[maybe_unused]] const std::array<MotorSetup, kMotorCount>& motors,
      [[maybe_unused]] bool lockstep, [[maybe_unused]] bool firmware_started,
      [[maybe_unused]] std::optional<std::uint64_t> ticks_diverge_at) {
#ifdef EP_HAVE_DDS
    if (!subscriber_ && !through_tunnel_) return std::nullopt;
    std::vector<telemetry::TelemetryRecord> records;
    // The firmware waits for acknowledgments before exiting; what is left arrives quickly.
    const int wait_ms = firmware_started ? 300 : 1000;
    if (through_tunnel_) {
      while (std::optional<std::string> sample = tunnel_->next_telemetry(wait_ms)) {
        records.push_back(tunnel::telemetry_from_json(*sample));
      }
    } else {
      while (std::optional<telemetry::TelemetryRecord> record =
                 subscriber_->next(std::chrono::milliseconds(wait_ms))) {
        records.push_back(std::move(*record));
      }
    }
    return check_telemetry(records, plant, motors, lockstep, ticks_diverge_at);
#else
    return std::nullopt;
#endif
  }

 private:
  tunnel::TunnelBus* tunnel_;
#ifdef EP_HAVE_DDS
  bool through_tunnel_ = false;
  std::unique_ptr<telemetry::TelemetrySubscriber> subscriber_;
#endif
};

// Gives the firmware time to open its bus and, with DDS, to be discovered.
void wait_until_ready(FirmwareUnderTest* firmware, const SeedTelemetry& telemetry,
                      const std::filesystem::path& firmware_log_path) {
  const Clock::time_point ready_by = Clock::now() + std::chrono::seconds(20);
  bool ready = false;
  while (!ready && Clock::now() < ready_by) {
    if (firmware && firmware->poll()) {
      throw InputError("the firmware exited with status " + std::to_string(*firmware->poll()) +
                       " before the run; its output is in " + firmware_log_path.string());
    }
    ready = telemetry.discovered();
    if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (firmware && !ready) std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

// The firmware's final state, its SAFE cause and how many ticks after the fault became
// detectable it went SAFE: from its telemetry when there is some (a SAFE on the harness's own
// stop request does not count), else from what the plant saw on the bus (its zero-torque tick).
// Where the firmware's ticks stopped corresponding to the plant's (`ticks_diverged`: a second
// SYNC producer gave it more), the tick is the bus's.
void record_safe_state(SeedOutcome& result, const BusPlant& plant, bool ticks_diverged) {
  std::optional<std::uint64_t> safe_tick = plant.safe_tick();  // plant ticks
  std::string safe_cause;
  if (result.telemetry) {
    const TelemetryCheck& check = *result.telemetry;
    const bool safe_on_its_own =
        check.first_safe_tick && check.first_safe_cause != "stop_requested";
    if (safe_on_its_own) {
      safe_cause = check.first_safe_cause;
      if (!ticks_diverged && check.tick_offset) {
        safe_tick = std::uint64_t(std::int64_t(*check.first_safe_tick) - *check.tick_offset);
      }
    }
    // The state it was in when the harness stopped it: its last sample before the stop.
    result.final_state =
        safe_on_its_own ? "SAFE" : (check.first_safe_tick ? "RUN" : check.last_state);
    if (!check.passed)
      result.failures.push_back(seed_failure(result, "telemetry check: " + check.problem));
  } else {
    result.final_state = safe_tick ? "SAFE" : (plant.armed() ? "RUN" : "ARMING");
    if (safe_tick) safe_cause = "unknown (no telemetry)";
  }
  result.safe_cause = safe_cause;
  if (safe_tick && result.detectable_tick) {
    result.safe_latency_ticks = std::int64_t(*safe_tick) - std::int64_t(*result.detectable_tick);
  }
}

// Lockstep only: every tick's commands in the recording against the fixed-point reference.
void check_recording(SeedOutcome& result, const Bench& bench,
                     const std::vector<LoggedFrame>& recording) {
  result.bit_exact = check_bit_exact(recording, bench.weights, bench.motors);
  const BitExactResult& bit_exact = *result.bit_exact;
  if (bit_exact.ticks_checked == 0) {
    result.failures.push_back(seed_failure(
        result, "bit-exact check: no tick to check (the firmware never commanded every motor)"));
  } else if (!bit_exact.passed()) {
    result.failures.push_back(seed_failure(
        result,
        "bit-exact check: " + std::to_string(bit_exact.ticks_checked - bit_exact.ticks_matching) +
            " of " + std::to_string(bit_exact.ticks_checked) +
            " ticks differ from the fixed-point reference"));
  }
}

// On the stand: every tick's commands in the recording are the plan's, recomputed from the
// replies the firmware had; the recording reads as ep identify reads it.
void check_plan_played(SeedOutcome& result, const Bench& bench) {
  identify::BusMap map;
  for (std::size_t joint = 0; joint < bench.motors.size(); ++joint) {
    map.can_id[joint] = bench.motors[joint].can_id;
    map.direction[joint] = bench.motors[joint].direction;
  }
  map.actuators = bench.options.actuators;
  try {
    const identify::StandLog log = identify::read_stand_log(result.candump_path, map, *bench.plan);
    RunConfig envelope;
    for (std::size_t joint = 0; joint < bench.motors.size(); ++joint) {
      envelope.actuator.peak_torque_nm[joint] =
          fixed::dequantize(bench.weights.actuators[joint].torque_limit, bench.weights.torque_scale);
      envelope.actuator.no_load_speed_rad_s[joint] = bench.weights.actuators[joint].no_load_speed_rad_s;
    }
    const identify::PlanReplay replay =
        identify::replay_plan(log, *bench.plan, envelope.actuator, map.actuators.ranges);
    if (replay.first_mismatch_tick >= 0) {
      result.failures.push_back(seed_failure(
          result, "plan check: tick " + std::to_string(replay.first_mismatch_tick) + " commands " +
                      std::to_string(replay.logged_nm) + " N m to " +
                      std::string(robot::kActuatedJointNames[std::size_t(replay.joint)]) +
                      ", the plan " + std::to_string(replay.replayed_nm) + " N m"));
    }
  } catch (const InputError& error) {
    result.failures.push_back(seed_failure(result, std::string("plan check: ") + error.what()));
  }
}

// The recording must end with every motor released (zero torque, then exit motor mode).
void check_release_of_motors(SeedOutcome& result, const Bench& bench,
                             const std::vector<LoggedFrame>& recording) {
  result.release = check_release(recording, bench.motors);
  if (!result.release->passed()) {
    result.failures.push_back(seed_failure(result, "release check: " + result.release->problem));
  }
}

// The scenario's second node on the bus, when it has one: its own socket (sending only) and its
// own recording beside the plant's.
class SecondNode {
 public:
  SecondNode(const HilSetup& setup, Bus& bus, const Bench& bench, const std::string& stem) {
    const bool needed = std::any_of(setup.scenario.faults.begin(), setup.scenario.faults.end(),
                                    [](const Fault& fault) { return is_rogue_fault(fault.type); });
    if (!needed) return;
    can::SocketOptions options;
    options.receive_nothing = true;
    port_ = bus.open_port(options);
    path_ = setup.out_dir / (stem + "-second-node.log");
    log_ = std::make_unique<CandumpLog>(path_, bus.interface());
    rogue_ = std::make_unique<RogueNode>(*port_, setup.scenario, bench.motors,
                                         bench.options.actuators.reply_can_id, log_.get());
  }

  RogueNode* rogue() { return rogue_.get(); }

  void finish(SeedOutcome& result) {
    if (!rogue_) return;
    log_->finish();
    result.second_node_path = path_;
    result.second_node_frames = rogue_->counters().frames_sent;
    if (rogue_->counters().send_failures > 0) {
      result.failures.push_back(seed_failure(
          result, "the second node could not send " +
                      std::to_string(rogue_->counters().send_failures) + " of its frames"));
    }
  }

 private:
  std::unique_ptr<BusPort> port_;
  std::filesystem::path path_;
  std::unique_ptr<CandumpLog> log_;
  std::unique_ptr<RogueNode> rogue_;
};

// One seed: the plant on the bus, the firmware started against it, the episode walked, the
// firmware stopped, its telemetry and the recording checked, and the host's own run beside it.
SeedOutcome run_seed(std::uint64_t seed, const HilSetup& setup, Bus& bus,
                     tunnel::TunnelBus* tunnel, const Bench& bench, const Design& design,
                     EpisodeRunner& runner) {
  SeedOutcome result;
  result.seed = seed;
  const std::string stem = "seed-" + std::to_string(seed);
  result.candump_path = setup.out_dir / (stem + ".log");
  result.firmware_log_path = setup.out_dir / (stem + "-firmware.log");

  // The plant hears only what its drivers serve, their command ids: a flood of other traffic
  // stays in the kernel.
  std::array<can::IdFilter, kMotorCount> command_ids{};
  for (int index = 0; index < kMotorCount; ++index) {
    command_ids[std::size_t(index)] = {bench.motors[std::size_t(index)].can_id, 0x7FF};
  }
  can::SocketOptions socket_options;
  socket_options.filters = command_ids;
  socket_options.receive_buffer_bytes = 8 << 20;
  const std::unique_ptr<BusPort> port = bus.open_port(socket_options);
  SeedTelemetry telemetry(setup.dds_domain, tunnel);
  std::unique_ptr<FirmwareUnderTest> firmware =
      start_firmware(setup, bench, tunnel, result.firmware_log_path);
  wait_until_ready(firmware.get(), telemetry, result.firmware_log_path);

  CandumpLog log(result.candump_path, bus.interface());
  SecondNode second_node(setup, bus, bench, stem);
  PlantOptions options = bench.options;
  options.random_seed = seed * 0x9E3779B97F4A7C15ull + 1;
  BusPlant plant(*port, bench.motors, setup.scenario, options, &log, second_node.rogue());
  const Clock::time_point start = Clock::now();
  const BuiltRobot* built = bench.built ? &*bench.built : nullptr;
  const EpisodeResult episode = runner.run(design, seed, nullptr, &plant, built);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.distance_m = episode.distance_m;
  result.fell = episode.fell;
  result.control_steps = episode.steps;
  result.simulated_s = double(episode.steps) * bench.period_s;
  result.ticks = plant.tick_count();
  result.counters = plant.counters();
  if (!plant.bus_failure().empty()) {
    // The bus itself, not the firmware: the recording so far is kept.
    result.failures.push_back(seed_failure(result, "the bus failed: " + plant.bus_failure()));
  }
  result.detectable_tick = plant.detectable_tick();
  if (bench.plan && plant.first_run_tick()) {
    // The plan's end is what the firmware must act on: the tick after its last.
    result.detectable_tick = *plant.first_run_tick() + bench.plan->total_ticks();
  }
  if (firmware) {
    // Stopped as a service manager stops it; its stop sequence goes into the recording too.
    firmware->request_stop();
    plant.record_until_stopped([&] { return firmware->poll().has_value(); }, 0.05, 5.0);
    result.firmware_exit_status = firmware->stop(std::chrono::milliseconds(5000));
  }
  log.finish();
  second_node.finish(result);
  const std::vector<LoggedFrame> recording = read_candump_file(result.candump_path);
  if (firmware) check_release_of_motors(result, bench, recording);

  // A second SYNC producer gives the firmware ticks the plant does not have.
  const bool second_producer =
      std::any_of(setup.scenario.faults.begin(), setup.scenario.faults.end(),
                  [](const Fault& fault) { return fault.type == FaultType::second_sync; });
  result.telemetry = telemetry.check(plant, bench.motors, setup.lockstep, firmware != nullptr,
                                     second_producer ? plant.detectable_tick() : std::nullopt);
  record_safe_state(result, plant, second_producer);
  if (bench.plan) {
    check_plan_played(result, bench);
  } else {
    if (setup.lockstep) check_recording(result, bench, recording);
    // The host's own run of the same design and seed: what the HIL is measured against.
    result.host_distance_m = runner.run(design, seed, nullptr, nullptr, built).distance_m;
  }
  judge_seed(result, setup.scenario.expect);
  return result;
}

}  // namespace

HilOutcome run_hil(const HilSetup& setup) {
  const Scenario& scenario = setup.scenario;
  for (const Fault& fault : scenario.faults) {
    if (fault.type == FaultType::second_sync && !setup.lockstep) {
      throw InputError("scenario '" + scenario.name +
                       "': a second_sync fault needs lockstep (in real time nobody sends SYNC)");
    }
  }
  const DesignFile design_file = load_design_file(setup.design_path);
  Bench bench;
  bench.weights = read_weights_file(setup.weights_path).weights;
  RunConfig config = design_file.config;
  config.episode.muscles = MuscleRealization::physical;
  config.episode.control_steps = scenario.control_steps;
  bench.period_s = double(bench.weights.control_period_us) * 1e-6;
  if (std::abs(bench.period_s - config.episode.control_period_s) > 1e-9) {
    throw InputError("the weights run at " + std::to_string(bench.weights.control_period_us) +
                     " us but the design's control period is " +
                     std::to_string(config.episode.control_period_s) + " s: not the same design");
  }
  if (scenario.calibration_plan) {
    bench.plan_path = std::filesystem::absolute(*scenario.calibration_plan);
    bench.plan = identify::read_plan_file(*bench.plan_path);
    if (const calibration::PlanFit fit = calibration::check_plan_fit(*bench.plan, bench.weights);
        !fit.fits()) {
      std::array<char, 200> problem{};
      calibration::describe_plan_fit(fit, problem);
      throw InputError("scenario '" + scenario.name + "': the calibration plan " + problem.data());
    }
    if (std::uint64_t(scenario.control_steps) < bench.plan->total_ticks() + 1) {
      throw InputError("scenario '" + scenario.name + "': control_steps " +
                       std::to_string(scenario.control_steps) + " do not cover the plan's " +
                       std::to_string(bench.plan->total_ticks()) + " ticks");
    }
  }
  validate_run_config(config);
  const RobotModel robot =
      load_design_model(design_file, config, bench.plan ? Mount::stand : Mount::floor);
  if (scenario.variations) {
    bench.built = draw_robot(read_variations_file(*scenario.variations), robot,
                             robot_seed(scenario.robot_seed));
  }
  if (scenario.foot_load_kg > 0) {
    if (!bench.built) bench.built = nominal_robot(robot);
    bench.built->foot_load_kg = scenario.foot_load_kg;
  }

  const motor::ActuatorsConfig actuators = bench_actuators(setup, bench.weights);
  bench.motors = emulated_motors(bench.weights, actuators, scenario);
  bench.options = plant_options(setup, bench.period_s, actuators);
  std::filesystem::create_directories(setup.out_dir);
  bench.actuators_path = setup.out_dir / "actuators.json";
  write_file_atomically(bench.actuators_path, actuators_file_text(actuators));

  HilOutcome outcome;
  outcome.torque_limit_nm = largest_torque_limit_nm(bench.weights);
  // The robot the plant was, for scoring what is identified from its recordings.
  if (bench.built) outcome.robot = built_robot_json(*bench.built, robot);
  EpisodeRunner runner(robot, config);
  // The bus: this host's interface, or the VM's through the tunnel (its boot: up to 120 s).
  std::unique_ptr<tunnel::TunnelBus> tunnel;
  std::unique_ptr<Bus> bus;
  if (setup.tunnel_socket) {
    tunnel = std::make_unique<tunnel::TunnelBus>(*setup.tunnel_socket, setup.interface, 120.0);
    if (setup.firmware_path.empty()) {
      throw InputError("through the tunnel the harness starts the firmware in the VM: "
                       "--firmware-elsewhere does not apply");
    }
  } else {
    bus = std::make_unique<SocketCanBus>(setup.interface);
  }
  Bus& used = tunnel ? static_cast<Bus&>(*tunnel) : *bus;
  for (const std::uint64_t seed : scenario.seeds) {
    outcome.seeds.push_back(
        run_seed(seed, setup, used, tunnel.get(), bench, design_file.design, runner));
  }
  judge_run(outcome, scenario.expect, motor::value_step(bench.motors[0].ranges.torque_nm, 12));
  return outcome;
}

}  // namespace ep::hil
