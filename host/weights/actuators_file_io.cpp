#include "host/weights/actuators_file_io.h"

#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "shared/motor/actuators_file.h"

namespace ep {

motor::ActuatorsConfig read_actuators_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError("cannot read actuators file '" + path.string() + "'");
  const std::string text{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  motor::ActuatorsConfig actuators;
  const motor::ActuatorsFileResult result = motor::parse_actuators_file(text, actuators);
  if (!result.ok) {
    throw InputError("actuators file '" + path.string() + "': " + result.message.data());
  }
  return actuators;
}

std::string actuators_file_text(const motor::ActuatorsConfig& actuators) {
  const motor::ActuatorRanges& ranges = actuators.ranges;
  auto range = [](const motor::ValueRange& value) { return nlohmann::json{value.min, value.max}; };
  const nlohmann::json document = {
      {"format", motor::kActuatorsFormat},
      {"version", motor::kActuatorsFileVersion},
      {"ranges",
       {{"position_rad", range(ranges.position_rad)},
        {"velocity_rad_s", range(ranges.velocity_rad_s)},
        {"kp", range(ranges.kp)},
        {"kd", range(ranges.kd)},
        {"torque_nm", range(ranges.torque_nm)}}},
      {motor::kReplyBytes.key, actuators.reply_bytes},
      {motor::kReplyCanId.key, actuators.reply_can_id},
      {motor::kBitrate.key, actuators.bitrate_bps},
      {"bus_of_joint", actuators.bus_of_joint},
      {"zero_offset_rad", actuators.zero_offset_rad},
      {motor::kMaxBusLoad.key, actuators.max_bus_load},
      {motor::kArmingTimeout.key, actuators.arming_timeout_ticks},
      {motor::kFeedbackTimeout.key, actuators.feedback_timeout_ticks},
      {motor::kJointRangeMargin.key, actuators.joint_range_margin_rad},
      {motor::kEncoderStuckReplies.key, actuators.encoder_stuck_replies},
      {motor::kEncoderStuckVelocity.key, actuators.encoder_stuck_velocity_rad_s},
      {motor::kRejectedFeedbackTicks.key, actuators.rejected_feedback_ticks},
      {motor::kBadSyncFrames.key, actuators.bad_sync_frames},
      {motor::kEarlySyncFraction.key, actuators.early_sync_fraction}};
  return document.dump(2) + "\n";
}

}  // namespace ep
