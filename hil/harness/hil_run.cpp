#include "hil/harness/hil_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "hil/harness/firmware_process.h"
#include "hil/harness/hil_judgement.h"
#include "hil/plant/bus_plant.h"
#include "hil/plant/candump_log.h"
#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/export/weights_file_loading.h"
#include "host/sim/design_model.h"
#include "host/sim/episode_runner.h"
#include "shared/fixed/scale_conversion.h"
#ifdef EP_HAVE_DDS
#include "host/telemetry/telemetry_subscriber.h"
#endif

namespace ep::hil {
namespace {

using Clock = std::chrono::steady_clock;

// The firmware and the plant must agree on the motors: the plant writes the actuators file the
// firmware it starts reads, from the same values it emulates.
std::string actuators_file(const std::array<MotorSetup, kMotorCount>& motors,
                           const JointArray& no_load_speed_rad_s, const PlantOptions& options) {
  const motor::ActuatorRanges& ranges = motors[0].ranges;
  nlohmann::json document = {
      {"format", "ep-actuators"},
      {"version", 1},
      {"ranges",
       {{"position_rad", {ranges.position_rad.min, ranges.position_rad.max}},
        {"velocity_rad_s", {ranges.velocity_rad_s.min, ranges.velocity_rad_s.max}},
        {"kp", {ranges.kp.min, ranges.kp.max}},
        {"kd", {ranges.kd.min, ranges.kd.max}},
        {"torque_nm", {ranges.torque_nm.min, ranges.torque_nm.max}}}},
      {"reply_bytes", motors[0].reply_bytes},
      {"reply_can_id", kReplyId},
      {"bus_of_joint", {0, 0, 0, 0, 0, 0}},
      {"feedback_timeout_ticks", options.feedback_timeout_ticks},
      {"encoder_stuck_replies", options.encoder_stuck_replies},
      {"encoder_stuck_velocity_rad_s", options.encoder_stuck_velocity_rad_s}};
  nlohmann::json zero = nlohmann::json::array(), speed = nlohmann::json::array();
  for (int joint = 0; joint < kMotorCount; ++joint) {
    zero.push_back(motors[std::size_t(joint)].zero_offset_rad);
    speed.push_back(float(no_load_speed_rad_s[std::size_t(joint)]));
  }
  document["zero_offset_rad"] = zero;
  document["no_load_speed_rad_s"] = speed;
  return document.dump(2) + "\n";
}

}  // namespace

HilOutcome run_hil(const HilSetup& setup) {
  const Scenario& scenario = setup.scenario;
  const DesignFile design_file = load_design_file(setup.design_path);
  const fixed::ControllerWeights weights = load_weights_file(setup.weights_path).weights;
  RunConfig config = design_file.config;
  config.episode.muscles = MuscleRealization::physical;
  config.episode.control_steps = scenario.control_steps;
  const double period_s = double(weights.control_period_us) * 1e-6;
  if (std::abs(period_s - config.episode.control_period_s) > 1e-9) {
    throw InputError("the weights run at " + std::to_string(weights.control_period_us) +
                     " us but the design's control period is " +
                     std::to_string(config.episode.control_period_s) + " s: not the same design");
  }
  validate_run_config(config);
  const RobotModel robot = load_design_model(design_file, config.episode.physics_step_s);

  std::array<MotorSetup, kMotorCount> motors{};
  HilOutcome outcome;
  for (int joint = 0; joint < kMotorCount; ++joint) {
    const fixed::JointActuator& actuator = weights.actuators[std::size_t(joint)];
    MotorSetup& motor = motors[std::size_t(joint)];
    motor.can_id = actuator.can_id;
    motor.direction = actuator.direction;
    motor.reply_bytes = std::size_t(scenario.reply_bytes);
    motor.timeout_ticks = scenario.driver_timeout_ticks;
    outcome.torque_limit_nm = std::max(
        outcome.torque_limit_nm, fixed::dequantize(actuator.torque_limit, weights.torque_scale));
  }
  PlantOptions options;
  options.lockstep = setup.lockstep;
  options.control_period_s = period_s;
  options.frame_wait_ms = setup.frame_wait_ms;
  // In real time the plant is not a real-time system: its state changes once per its own
  // period, unsynchronized with the firmware's ticks, and on a general-purpose host (more so
  // under qemu) it stalls for tens of ms now and then. The firmware it starts is told so: its
  // watchdog and stuck-encoder checks get 40 ticks (200 ms at 200 Hz) instead of the 5 and 3
  // meant for real drivers, which answer within a millisecond. Lockstep keeps the real ones.
  if (!setup.lockstep) {
    options.feedback_timeout_ticks = 40;
    options.encoder_stuck_replies = 40;
  }
  std::filesystem::create_directories(setup.out_dir);
  const std::filesystem::path actuators_path = setup.out_dir / "actuators.json";
  write_file_atomically(actuators_path,
                        actuators_file(motors, config.actuator.no_load_speed_rad_s, options));
  fixed::JointFloats no_load{};
  for (int joint = 0; joint < kMotorCount; ++joint) {
    no_load[std::size_t(joint)] = float(config.actuator.no_load_speed_rad_s[std::size_t(joint)]);
  }

  EpisodeRunner runner(robot, config);
  for (const std::uint64_t seed : scenario.seeds) {
    SeedOutcome result;
    result.seed = seed;
    const std::string stem = "seed-" + std::to_string(seed);
    result.candump_path = setup.out_dir / (stem + ".log");
    result.firmware_log_path = setup.out_dir / (stem + "-firmware.log");

    can::CanSocket socket;
    std::string error;
    if (!socket.open(setup.interface, {}, 8 << 20, error)) throw InputError(error);
#ifdef EP_HAVE_DDS
    std::unique_ptr<telemetry::TelemetrySubscriber> subscriber;
    if (setup.dds_domain >= 0) {
      telemetry::SubscriberOptions subscriber_options;
      subscriber_options.domain = setup.dds_domain;
      subscriber = std::make_unique<telemetry::TelemetrySubscriber>(subscriber_options);
    }
#endif
    std::unique_ptr<FirmwareProcess> firmware;
    if (!setup.firmware_path.empty()) {
      std::vector<std::string> arguments = {
          "--weights", setup.weights_path.string(), "--can", setup.interface,
          "--tick", setup.lockstep ? "sync" : "timer", "--actuators", actuators_path.string()};
      if (setup.dds_domain >= 0) {
        arguments.insert(arguments.end(), {"--dds-domain", std::to_string(setup.dds_domain)});
      } else {
        arguments.push_back("--no-dds");
      }
      firmware = std::make_unique<FirmwareProcess>(setup.firmware_path, arguments,
                                                   result.firmware_log_path);
    }
    // Give the firmware time to open its bus and, with DDS, to be discovered.
    const Clock::time_point ready_by = Clock::now() + std::chrono::seconds(20);
    bool ready = false;
    while (!ready && Clock::now() < ready_by) {
      if (firmware && firmware->poll()) {
        throw InputError("the firmware exited with status " + std::to_string(*firmware->poll()) +
                         " before the run; its output is in " + result.firmware_log_path.string());
      }
#ifdef EP_HAVE_DDS
      ready = subscriber ? subscriber->matched_writers() > 0 : true;
#else
      ready = true;
#endif
      if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (firmware && !ready) std::this_thread::sleep_for(std::chrono::milliseconds(500));

    CandumpLog log(result.candump_path, setup.interface);
    options.random_seed = seed * 0x9E3779B97F4A7C15ull + 1;
    BusPlant plant(socket, motors, scenario, options, &log);
    const Clock::time_point start = Clock::now();
    const EpisodeResult episode = runner.run(design_file.design, seed, nullptr, &plant);
    result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    result.distance_m = episode.distance_m;
    result.fell = episode.fell;
    result.control_steps = episode.steps;
    result.simulated_s = double(episode.steps) * period_s;
    result.ticks = plant.tick_count();
    result.counters = plant.counters();
    result.detectable_tick = plant.detectable_tick();
    if (firmware) {
      result.firmware_exit_status = firmware->stop(std::chrono::milliseconds(5000));
    }
    log.finish();

    std::optional<std::uint64_t> safe_tick = plant.safe_tick();  // plant ticks
    std::string safe_cause;
#ifdef EP_HAVE_DDS
    if (subscriber) {
      std::vector<telemetry::TelemetryRecord> records;
      // The firmware waits for acknowledgments before exiting; what is left arrives quickly.
      while (std::optional<telemetry::TelemetryRecord> record =
                 subscriber->next(std::chrono::milliseconds(firmware ? 300 : 1000))) {
        records.push_back(std::move(*record));
      }
      result.telemetry = check_telemetry(records, plant, motors, setup.lockstep);
      const TelemetryCheck& check = *result.telemetry;
      if (check.first_safe_tick && check.first_safe_cause != "stop_requested") {
        safe_cause = check.first_safe_cause;
        if (check.tick_offset) {
          safe_tick = std::uint64_t(std::int64_t(*check.first_safe_tick) - *check.tick_offset);
        }
      }
      // The state it was in when the harness stopped it: its last sample before the stop.
      result.final_state = check.first_safe_tick && check.first_safe_cause != "stop_requested"
                               ? "SAFE"
                               : (check.first_safe_tick ? "RUN" : check.last_state);
      if (!check.passed) result.failures.push_back(seed_failure(result, "telemetry check: " + check.problem));
    }
#endif
    if (!result.telemetry) {
      result.final_state = safe_tick ? "SAFE" : (plant.armed() ? "RUN" : "ARMING");
      if (safe_tick) safe_cause = "unknown (no telemetry)";
    }
    result.safe_cause = safe_cause;
    if (safe_tick && result.detectable_tick) {
      result.safe_latency_ticks = std::int64_t(*safe_tick) - std::int64_t(*result.detectable_tick);
    }

    if (setup.lockstep) {
      result.bit_exact = check_bit_exact(read_candump_file(result.candump_path), weights, motors, no_load);
      if (!result.bit_exact->passed()) {
        result.failures.push_back(seed_failure(
            result, "bit-exact check: " + std::to_string(result.bit_exact->ticks_checked -
                                                         result.bit_exact->ticks_matching) +
                        " of " + std::to_string(result.bit_exact->ticks_checked) +
                        " ticks differ from the fixed-point reference"));
      }
    }
    // The host's own run of the same design and seed: what the HIL is measured against.
    result.host_distance_m = runner.run(design_file.design, seed).distance_m;

    judge_seed(result, scenario.expect);
    outcome.seeds.push_back(std::move(result));
  }

  judge_run(outcome, scenario.expect, motor::value_step(motors[0].ranges.torque_nm, 12));
  return outcome;
}

}  // namespace ep::hil
