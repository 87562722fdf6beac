// The robot's side of the CAN bus for the HIL harness (docs/design.md 9.1): six emulated motor
// drivers answering the firmware, faults injected as the scenario says, every frame recorded.
// It is the episode's command source (host/sim/command_source.h): the host's episode runner
// steps MuJoCo with the physical muscle network and asks this plant, once per control period,
// what torques the motors produce; the plant gets them from the firmware over the bus.
//
// Lockstep (deterministic): per tick the plant delivers the replies due, sends SYNC (an empty
// frame on motor::kSyncCanId),
// waits for the firmware's frames, then the runner advances one control period. Replies are
// generated at the start of the tick after the command they answer, from the state there, so
// the firmware's tick k sees the robot at the start of period k, as the host's controller does.
// Real time: no SYNC; the firmware ticks on its timer, each frame is answered at once from the
// state at the start of the current period, and a period lasts its wall-clock time.
//
// Ticks before every motor is in motor mode and commanded (ARMING) do not advance the physics.
// A second node on the bus (hil/rogue/rogue_node.h), when the scenario has one, acts at fixed
// points of each tick; its frames on the motors' ids reach the drivers, as a real bus delivers
// them, but are not counted as the firmware's.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hil/bus/bus_port.h"
#include "hil/plant/emulated_motor.h"
#include "hil/rogue/rogue_node.h"
#include "hil/scenario/scenario.h"
#include "host/common/candump_log.h"
#include "host/sim/command_source.h"
#include "shared/motor/actuators_config.h"
#include "shared/robot/robot_layout.h"

namespace ep::hil {

inline constexpr int kMotorCount = robot::kActuatedJointCount;

struct PlantOptions {
  bool lockstep = true;
  double control_period_s = 0.005;
  // Lockstep: how long a tick waits for the firmware's frames before it goes on without them.
  int frame_wait_ms = 500;
  // ... until the firmware's first frame: a firmware that has just been discovered may still be
  // locking its memory and setting up its loop (seconds in a TCG guest), and a second SYNC it
  // has not answered yet reads to it as a second SYNC producer.
  int first_frame_wait_ms = 10000;
  // Lockstep, before the first SYNC: how long the bus must have been quiet of frames the
  // firmware sent before the plant started (they are dropped, see BusPlant::run_tick).
  int start_quiet_ms = 200;
  // Ticks the firmware may take to arm before the plant gives up on it.
  std::uint64_t arming_tick_limit = 2000;
  // The actuators file the firmware runs with: the id the drivers answer on, and the watchdog
  // and stuck-encoder thresholds, to know when a fault became detectable.
  motor::ActuatorsConfig actuators{};
  std::uint64_t random_seed = 1;
};

using FrameBytes = std::array<std::uint8_t, 8>;

// What the firmware sent in one plant tick, and what the motors did with it. (What the firmware
// received is in the candump recording, which the bit-exact check reads.)
struct TickRecord {
  std::uint64_t tick = 0;
  // The frame the firmware sent each motor this tick, if any (the first one, if several: a
  // firmware that went SAFE between SYNCs sends its zero torque after its tick's command), and
  // whether it was lost on the way to the driver.
  std::array<std::optional<FrameBytes>, kMotorCount> command{};
  std::array<bool, kMotorCount> command_lost{};
  std::array<float, kMotorCount> torque_nm{};  // what the motors produced, joint frame
};

struct PlantCounters {
  std::uint64_t frames_sent = 0;      // replies and SYNC the plant put on the bus
  std::uint64_t frames_received = 0;  // frames from the firmware
  std::uint64_t frames_lost = 0;      // dropped by the frame_loss fault, both ways
  std::uint64_t unknown_frames = 0;   // ids that are no motor's
  std::uint64_t foreign_frames = 0;   // commands to the motors from the second node
  std::uint64_t wait_timeouts = 0;    // lockstep ticks that ended without every motor's frame
  double max_command_nm = 0;          // largest |feed-forward torque| commanded [N m]
  std::uint64_t motion_ticks = 0;     // ticks with physics
  // Motion commands to the first motor and the wall-clock span between the first and the last
  // [s]: the firmware's command rate, (count - 1) / span (real time: its loop rate).
  std::uint64_t first_motor_commands = 0;
  double first_motor_command_span_s = 0;
  double command_rate_hz() const {
    return first_motor_commands > 1 && first_motor_command_span_s > 0
               ? double(first_motor_commands - 1) / first_motor_command_span_s
               : 0.0;
  }
};

class BusPlant final : public CommandSource {
 public:
  // `port`, `scenario`, `log` and `rogue` (both optional) must outlive this. The port
  // should receive only the motors' command ids.
  BusPlant(BusPort& port, const std::array<MotorSetup, kMotorCount>& motors,
           const Scenario& scenario, const PlantOptions& options, CandumpLog* log,
           RogueNode* rogue = nullptr);

  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override;
  bool finished() const override;

  // After the episode: records what is still sent on the bus (the firmware's stop sequence:
  // zero torque, then exit motor mode) until `stopped()` holds and the bus has been quiet for
  // `quiet_s`, or `timeout_s` passed. The drivers no longer act on it.
  void record_until_stopped(const std::function<bool()>& stopped, double quiet_s, double timeout_s);

  const std::vector<TickRecord>& ticks() const { return ticks_; }
  const PlantCounters& counters() const { return counters_; }
  // The first tick in which the firmware's SAFE sequence was seen on the bus: its zero-torque
  // tick (the tick before its first "exit motor mode" frames), when it had been running.
  std::optional<std::uint64_t> safe_tick() const { return safe_tick_; }
  // The first tick at which the scenario's fault could be detected by the firmware (for the
  // second node's faults: the tick of its first frame the firmware must not believe).
  std::optional<std::uint64_t> detectable_tick() const { return detectable_tick_; }
  std::optional<std::uint64_t> first_run_tick() const { return first_run_tick_; }
  bool armed() const { return physics_started_; }
  // What failed on the bus, which ended the episode ("" while it works).
  const std::string& bus_failure() const { return bus_failure_; }
  std::uint64_t tick_count() const { return tick_; }

 private:
  struct PendingReply {
    std::uint64_t release_tick;
    int motor;
    FrameBytes data;
    std::uint8_t size;
  };

  void run_tick(const std::array<float, kMotorCount>& angle,
                const std::array<float, kMotorCount>& velocity);
  void drop_frames_before_start();
  void apply_faults();
  bool active(const Fault& fault) const { return episode_step_ >= fault.start_step; }
  bool lose_frame();
  void send(std::uint32_t id, std::span<const std::uint8_t> data);
  void make_replies(const std::array<float, kMotorCount>& angle,
                    const std::array<float, kMotorCount>& velocity);
  void deliver_replies();
  void receive_frame(const can::Frame& frame, TickRecord& record,
                     std::array<bool, kMotorCount>& heard, bool& exit_seen, bool& motion_seen,
                     const std::array<float, kMotorCount>& angle,
                     const std::array<float, kMotorCount>& velocity);
  void note_delivery(int motor, const FrameBytes& data, std::uint8_t size);
  void log_frame(std::uint32_t id, std::span<const std::uint8_t> data);
  double now_s() const;

  BusPort& port_;
  std::array<EmulatedMotor, kMotorCount> motors_;
  const Scenario& scenario_;
  PlantOptions options_;
  CandumpLog* log_;
  RogueNode* rogue_;
  std::mt19937_64 random_;

  std::uint64_t tick_ = 0;
  int episode_step_ = -1;
  bool physics_started_ = false;
  bool bus_silent_ = false;
  int delay_ticks_ = 0;
  double loss_rate_ = 0;
  std::vector<PendingReply> pending_;
  std::array<std::uint64_t, kMotorCount> last_delivery_tick_{};
  std::array<std::uint32_t, kMotorCount> stuck_deliveries_{};
  std::array<std::optional<float>, kMotorCount> last_delivered_position_{};
  std::vector<TickRecord> ticks_;
  PlantCounters counters_;
  bool ever_ran_ = false;
  std::optional<std::uint64_t> safe_tick_;
  std::optional<std::uint64_t> detectable_tick_;
  std::optional<std::uint64_t> first_run_tick_;
  double realtime_start_s_ = 0;
  double first_command_s_ = 0;
  int frames_this_tick_ = 0;
  DeliveredReplies delivered_{};  // the replies put on the bus this tick
  std::string bus_failure_;
};

}  // namespace ep::hil
