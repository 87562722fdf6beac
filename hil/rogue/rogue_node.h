// A second node on the HIL bus, inside the harness: it sends what a faulty or hostile node would
// (the scenario's rogue faults, hil/scenario/scenario.h), so a scenario can show that the
// firmware believes only what a healthy bus can say. It has its own port, as a separate node
// has, and receives nothing. The plant drives it at fixed points of each tick, so a lockstep run
// stays deterministic: before_sync after the drivers' replies went out, after_sync after the
// plant's SYNC. What it sends goes into its own recording, apart from the plant's, and the plant
// asks it which of the frames on the motors' command ids were its own, so the judgement counts
// only the firmware's commands.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>

#include "hil/bus/bus_port.h"
#include "host/common/candump_log.h"
#include "hil/plant/emulated_motor.h"
#include "hil/scenario/scenario.h"
#include "shared/robot/robot_layout.h"

namespace ep::hil {

// A driver's reply as the plant put it on the bus this tick.
struct DeliveredReply {
  std::array<std::uint8_t, 8> data{};
  std::uint8_t size = 0;
};

using DeliveredReplies = std::array<std::optional<DeliveredReply>, robot::kActuatedJointCount>;

struct RogueCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;  // frames the bus refused (a full queue)
};

class RogueNode {
 public:
  // `port` (opened to send only), `scenario`, `motors` and `log` (optional) must outlive this.
  RogueNode(BusPort& port, const Scenario& scenario,
            const std::array<MotorSetup, robot::kActuatedJointCount>& motors,
            std::uint32_t reply_can_id, CandumpLog* log);

  // Whether the scenario has a fault this node sends.
  bool has_faults() const;

  // Before the plant's SYNC of `tick` (episode step `episode_step`, -1 while arming), after the
  // drivers' replies of that tick (`replies`). `time_s`: the recording's time of the tick.
  void before_sync(std::uint64_t tick, int episode_step, const DeliveredReplies& replies,
                   double time_s);
  // Right after the plant's SYNC of `tick`.
  void after_sync(std::uint64_t tick, int episode_step, double time_s);

  // Whether `frame`, received on a motor's command id, is one this node sent (each frame it
  // sent is claimed once, in the order sent).
  bool claims(const can::Frame& frame);

  // The tick of the first frame the firmware should not believe (bus_noise and flood have
  // none: they must be ignored).
  std::optional<std::uint64_t> first_offending_tick() const { return first_offending_tick_; }
  const RogueCounters& counters() const { return counters_; }

 private:
  bool active(FaultType type, int episode_step, const Fault** found = nullptr) const;
  void send(std::uint32_t id, std::span<const std::uint8_t> data, double time_s, bool offending,
            std::uint64_t tick);

  BusPort& port_;
  const Scenario& scenario_;
  const std::array<MotorSetup, robot::kActuatedJointCount>& motors_;
  std::uint32_t reply_can_id_;
  CandumpLog* log_;
  // Commands sent on the motors' ids, not yet seen by the plant.
  std::deque<can::Frame> unclaimed_;
  std::uint32_t flood_sequence_ = 0;
  int frames_this_tick_ = 0;
  std::optional<std::uint64_t> first_offending_tick_;
  RogueCounters counters_;
};

}  // namespace ep::hil
