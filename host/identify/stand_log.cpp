#include "host/identify/stand_log.h"

#include <cmath>
#include <optional>

#include "host/common/candump_file.h"
#include "host/common/input_error.h"
#include "shared/fixed/robot_controller_step.h"
#include "shared/motor/mit_protocol.h"

namespace ep::identify {
namespace {

constexpr int kJoints = robot::kActuatedJointCount;

enum class BurstKind { arming, motion, exit, mixed };

// One tick's commands, and the joint state reported before them.
struct Burst {
  std::array<bool, kJoints> commanded{};
  std::array<motor::CommandFrame, kJoints> data{};
  StandTick state;
  std::size_t count = 0;

  BurstKind kind() const {
    int arming = 0, motion = 0, exits = 0;
    for (int joint = 0; joint < kJoints; ++joint) {
      if (!commanded[std::size_t(joint)]) continue;
      switch (motor::classify_command(data[std::size_t(joint)])) {
        case motor::CommandKind::enter_motor_mode: ++arming; break;
        case motor::CommandKind::exit_motor_mode: ++exits; break;
        case motor::CommandKind::motion: ++motion; break;
        default: break;
      }
    }
    if (motion == kJoints) return BurstKind::motion;
    if (exits > 0 && arming == 0 && motion == 0) return BurstKind::exit;
    if (arming > 0 && motion == 0 && exits == 0) return BurstKind::arming;
    return BurstKind::mixed;
  }
};

int joint_of_command(std::uint32_t id, const BusMap& map) {
  for (int joint = 0; joint < kJoints; ++joint) {
    if (map.can_id[std::size_t(joint)] == id) return joint;
  }
  return -1;
}

int joint_of_motor(std::uint8_t motor_id, const BusMap& map) {
  return joint_of_command(motor_id, map);
}

}  // namespace

StandLog read_stand_log(const std::filesystem::path& path, const BusMap& map,
                        const calibration::CalibrationPlan& plan) {
  const std::vector<LoggedFrame> frames = read_candump_file(path);
  auto refuse = [&](const std::string& why) {
    throw InputError("stand recording '" + path.string() + "': " + why);
  };
  if (frames.empty()) refuse("holds no frames");
  StandLog log;
  log.frames = frames.size();
  const motor::ActuatorRanges& ranges = map.actuators.ranges;
  // The newest state each joint's motor reported, joint frame.
  StandTick reported;
  std::array<bool, kJoints> heard{};
  std::vector<Burst> bursts;
  std::optional<Burst> open;
  std::size_t replies = 0;
  auto close = [&] {
    if (open) bursts.push_back(*open);
    open.reset();
  };
  for (const LoggedFrame& logged : frames) {
    const can::Frame& frame = logged.frame;
    if (frame.id == map.actuators.reply_can_id) {
      motor::MotorReply reply;
      if (frame.size != map.actuators.reply_bytes ||
          !motor::decode_reply(frame.bytes(), ranges, reply)) {
        continue;  // what the firmware would not take either
      }
      const int joint = joint_of_motor(reply.motor_id, map);
      if (joint < 0) continue;
      const std::size_t j = std::size_t(joint);
      // In single precision, as the firmware mounts its replies: the replayed plan then sees
      // exactly the state the firmware saw.
      const float direction = float(map.direction[j]);
      reported.angle_rad[j] = double(fixed::joint_angle_from_motor(
          map.direction[j], map.actuators.zero_offset_rad[j], reply.position_rad));
      reported.velocity_rad_s[j] = double(direction * reply.velocity_rad_s);
      reported.reported_torque_nm[j] = double(direction * reply.torque_nm);
      heard[j] = true;
      ++replies;
      // A reply after this tick's commands is the next tick's state.
      close();
      continue;
    }
    const int joint = joint_of_command(frame.id, map);
    if (joint < 0 || frame.size != motor::kCommandSize) continue;  // SYNC and other traffic
    const std::size_t j = std::size_t(joint);
    if (open && open->commanded[j]) close();  // a second command to a motor: the next tick
    if (!open) {
      open.emplace();
      open->state = reported;
    }
    open->commanded[j] = true;
    std::copy_n(frame.data.begin(), motor::kCommandSize, open->data[j].begin());
    ++open->count;
  }
  close();
  if (replies == 0) {
    refuse("holds no replies from the motors with CAN ids " + std::to_string(map.can_id[0]) +
           " to " + std::to_string(map.can_id[5]) + " on reply id " +
           std::to_string(map.actuators.reply_can_id) +
           " (a recording of another robot or bus? give --weights and --actuators)");
  }
  for (int joint = 0; joint < kJoints; ++joint) {
    if (!heard[std::size_t(joint)]) {
      refuse("holds no reply from " + std::string(robot::kActuatedJointNames[std::size_t(joint)]) +
             "'s motor (CAN id " + std::to_string(map.can_id[std::size_t(joint)]) + ")");
    }
  }
  // Arming, then motion bursts; the last motion burst before the exit frames is the SAFE
  // sequence's zero torque.
  std::size_t index = 0;
  while (index < bursts.size() && bursts[index].kind() != BurstKind::motion) {
    log.arming_bursts += bursts[index].kind() == BurstKind::arming;
    ++index;
  }
  if (log.arming_bursts == 0) refuse("never arms the motors (no enter-motor-mode frames)");
  std::vector<const Burst*> motion;
  while (index < bursts.size() && bursts[index].kind() == BurstKind::motion) {
    motion.push_back(&bursts[index]);
    ++index;
  }
  const bool exits = index < bursts.size() && bursts[index].kind() == BurstKind::exit;
  if (!exits) {
    refuse(index < bursts.size()
               ? "the firmware's commands stop being one motion command per motor after " +
                     std::to_string(motion.size()) + " ticks"
               : "ends without the firmware's exit-motor-mode frames after " +
                     std::to_string(motion.size()) + " ticks: truncated, or the recording "
                     "stopped before the firmware did");
  }
  log.released = true;
  if (motion.empty()) refuse("holds no tick of the plan");
  motion.pop_back();  // the SAFE sequence's zero torque
  const std::uint64_t expected = plan.total_ticks();
  if (motion.size() < expected) {
    refuse("the firmware stopped after " + std::to_string(motion.size()) + " of the plan's " +
           std::to_string(expected) + " ticks (it went SAFE during the plan, or the recording "
           "was made with another plan)");
  }
  if (motion.size() > expected) {
    refuse("holds " + std::to_string(motion.size()) + " ticks, the plan " +
           std::to_string(expected) + ": recorded with another plan");
  }
  for (const Burst* burst : motion) {
    StandTick tick = burst->state;
    for (int joint = 0; joint < kJoints; ++joint) {
      motor::MotorCommand command;
      motor::decode_command(burst->data[std::size_t(joint)], ranges, command);
      tick.command_nm[std::size_t(joint)] =
          double(map.direction[std::size_t(joint)]) * double(command.torque_nm);
    }
    log.ticks.push_back(tick);
  }
  return log;
}

PlanReplay replay_plan(const StandLog& log, const calibration::CalibrationPlan& plan,
                       const ActuatorConfig& envelope, const motor::ActuatorRanges& ranges) {
  std::array<motor::TorqueSpeedLimits<float>, kJoints> limits{};
  for (std::size_t joint = 0; joint < std::size_t(kJoints); ++joint) {
    limits[joint] = {float(envelope.peak_torque_nm[joint]),
                     float(envelope.no_load_speed_rad_s[joint])};
  }
  const double tolerance_nm = 2.0 * double(motor::value_step(ranges.torque_nm, 12));
  PlanReplay replay;
  for (std::size_t index = 0; index < log.ticks.size(); ++index) {
    const StandTick& tick = log.ticks[index];
    std::array<float, kJoints> angle{}, velocity{}, torque{};
    for (std::size_t joint = 0; joint < std::size_t(kJoints); ++joint) {
      angle[joint] = float(tick.angle_rad[joint]);
      velocity[joint] = float(tick.velocity_rad_s[joint]);
    }
    calibration::plan_command(plan, index, limits, angle, velocity, torque);
    for (int joint = 0; joint < kJoints; ++joint) {
      const double logged = tick.command_nm[std::size_t(joint)];
      const double replayed = double(torque[std::size_t(joint)]);
      if (std::abs(logged - replayed) > tolerance_nm) {
        return {long(index), joint, logged, replayed};
      }
    }
  }
  return replay;
}

}  // namespace ep::identify
