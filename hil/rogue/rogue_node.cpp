#include "hil/rogue/rogue_node.h"

#include <algorithm>

#include "shared/motor/actuator_description.h"
#include "shared/motor/mit_protocol.h"

namespace ep::hil {
namespace {

// Unrelated traffic (flood, bus_noise) goes on ids no part of the robot uses.
constexpr std::uint32_t kFloodFirstId = 0x200;
constexpr std::uint32_t kFloodIds = 0x100;
constexpr std::uint32_t kUnrelatedId = 0x123;
constexpr std::uint8_t kUnknownMotorId = 0x7F;

bool same_frame(const can::Frame& a, const can::Frame& b) {
  return a.id == b.id && a.size == b.size &&
         std::equal(a.data.begin(), a.data.begin() + a.size, b.data.begin());
}

}  // namespace

RogueNode::RogueNode(BusPort& port, const Scenario& scenario,
                     const std::array<MotorSetup, robot::kActuatedJointCount>& motors,
                     std::uint32_t reply_can_id, CandumpLog* log)
    : port_(port),
      scenario_(scenario),
      motors_(motors),
      reply_can_id_(reply_can_id),
      log_(log) {}

bool RogueNode::has_faults() const {
  return std::any_of(scenario_.faults.begin(), scenario_.faults.end(),
                     [](const Fault& fault) { return is_rogue_fault(fault.type); });
}

bool RogueNode::active(FaultType type, int episode_step, const Fault** found) const {
  for (const Fault& fault : scenario_.faults) {
    if (fault.type != type || episode_step < fault.start_step) continue;
    if (found) *found = &fault;
    return true;
  }
  return false;
}

void RogueNode::send(std::uint32_t id, std::span<const std::uint8_t> data, double time_s,
                     bool offending, std::uint64_t tick) {
  const can::Frame frame = can::make_frame(id, data);
  const bool command = std::any_of(motors_.begin(), motors_.end(),
                                   [&](const MotorSetup& motor) { return motor.can_id == id; });
  // Listed before it is written: the plant may read it as soon as it is on the bus.
  if (command) unclaimed_.push_back(frame);
  if (!port_.send(frame)) {
    ++counters_.send_failures;
    if (command) unclaimed_.pop_back();
    return;
  }
  ++counters_.frames_sent;
  if (log_) log_->frame(time_s + 1e-6 * double(500 + frames_this_tick_++), id, data);
  if (offending && !first_offending_tick_) first_offending_tick_ = tick;
}

void RogueNode::before_sync(std::uint64_t tick, int episode_step, const DeliveredReplies& replies,
                            double time_s) {
  frames_this_tick_ = 0;
  if (episode_step < 0) return;  // the firmware is arming: the faults start with the walk
  const Fault* fault = nullptr;
  if (active(FaultType::bad_sync, episode_step)) {
    const std::array<std::uint8_t, 1> counter{1};  // a CANopen SYNC counter: not this bus's SYNC
    send(motor::kSyncCanId, counter, time_s, true, tick);
  }
  if (active(FaultType::spoofed_feedback, episode_step, &fault) &&
      replies[std::size_t(fault->joint)]) {
    DeliveredReply spoof = *replies[std::size_t(fault->joint)];
    // The genuine reply with its 12-bit velocity at the top code, +50 rad/s on an AK80-6.
    spoof.data[3] = 0xFF;
    spoof.data[4] = std::uint8_t(spoof.data[4] | 0xF0);
    send(reply_can_id_, std::span(spoof.data).first(spoof.size), time_s, true, tick);
  }
  if (active(FaultType::duplicate_feedback, episode_step, &fault) &&
      replies[std::size_t(fault->joint)]) {
    const DeliveredReply& copy = *replies[std::size_t(fault->joint)];
    send(reply_can_id_, std::span(copy.data).first(copy.size), time_s, true, tick);
  }
  if (active(FaultType::foreign_master, episode_step)) {
    for (const MotorSetup& motor : motors_) {
      motor::MotorCommand full;
      full.torque_nm = motor.ranges.torque_nm.max;
      send(motor.can_id, motor::encode_command(full, motor.ranges), time_s, true, tick);
    }
  }
  if (active(FaultType::flood, episode_step, &fault)) {
    for (int frame = 0; frame < fault->frames; ++frame) {
      const std::uint32_t sequence = flood_sequence_++;
      const std::array<std::uint8_t, 8> payload{std::uint8_t(sequence >> 24),
                                                std::uint8_t(sequence >> 16),
                                                std::uint8_t(sequence >> 8),
                                                std::uint8_t(sequence),
                                                0xF1,
                                                0x00,
                                                0xD0,
                                                0x0D};
      send(kFloodFirstId + sequence % kFloodIds, payload, time_s, false, tick);
    }
  }
  if (active(FaultType::bus_noise, episode_step)) {
    const std::array<std::uint8_t, 3> short_reply{motors_[0].can_id, 0x80, 0x00};
    send(reply_can_id_, short_reply, time_s, false, tick);
    motor::MotorReply nobody;
    nobody.motor_id = kUnknownMotorId;
    nobody.has_status = motors_[0].reply_bytes == motor::kReplyWithStatusSize;
    std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
    const std::size_t size = motor::encode_reply(nobody, motors_[0].ranges, bytes);
    send(reply_can_id_, std::span(bytes).first(size), time_s, false, tick);
    const std::array<std::uint8_t, 8> unrelated{0xDE, 0xAD, 0xBE, 0xEF, 0, 0, 0, 0};
    send(kUnrelatedId, unrelated, time_s, false, tick);
  }
}

void RogueNode::after_sync(std::uint64_t tick, int episode_step, double time_s) {
  if (episode_step < 0 || !active(FaultType::second_sync, episode_step)) return;
  send(motor::kSyncCanId, std::span<const std::uint8_t>(), time_s, true, tick);
}

bool RogueNode::claims(const can::Frame& frame) {
  const auto sent = std::find_if(unclaimed_.begin(), unclaimed_.end(),
                                 [&](const can::Frame& mine) { return same_frame(mine, frame); });
  if (sent == unclaimed_.end()) return false;
  unclaimed_.erase(sent);
  return true;
}

}  // namespace ep::hil
