// The actuators file (JSON): how the motors are fitted to one robot (shared/motor/actuators_config.h).
// The firmware reads it (`ep-firmware --actuators FILE`), and the HIL plant emulates the drivers
// it describes (`ep hil --actuators FILE`). Every key is optional; its default, unit and range
// are declared in shared/motor/actuator_description.h:
//
//   {
//     "format": "ep-actuators", "version": 2,
//     "ranges": {"position_rad": [min, max], "velocity_rad_s": [..], "kp": [..], "kd": [..],
//                "torque_nm": [..]},                   the MIT ranges of the drivers fitted
//     "reply_bytes": 6 or 8, "reply_can_id": id, "bitrate_bps": bit/s,
//     "bus_of_joint": [6 bus indices into --can], "zero_offset_rad": [6 motor positions],
//     "max_bus_load", "arming_timeout_ticks", "feedback_timeout_ticks",
//     "joint_range_margin_rad", "encoder_stuck_replies", "encoder_stuck_velocity_rad_s",
//     "rejected_feedback_ticks", "bad_sync_frames", "early_sync_fraction"
//   }
//
// Version 1 files also carried the motors' no-load speed, which now comes from the weights file
// (format 2) with the peak torque; they are refused with a message that says so. Unknown keys and
// values outside their range are refused with the key's name. Parsing only: the programs read
// the file. No heap, no exceptions.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string_view>

#include "shared/motor/actuators_config.h"
#include "shared/util/json_reader.h"

namespace ep::motor {

inline constexpr std::string_view kActuatorsFormat = "ep-actuators";
inline constexpr int kActuatorsFileVersion = 2;

struct ActuatorsFileResult {
  bool ok = true;
  std::array<char, 200> message{};  // when not ok: the key and the problem
  std::size_t offset = 0;           // byte of the text where it was found
};

namespace detail {

// A scalar key of the file: its declaration and where its value goes.
struct ActuatorsScalarKey {
  const ActuatorParameter* parameter;
  bool integer;
  void (*assign)(ActuatorsConfig&, double);
};

inline constexpr std::array<ActuatorsScalarKey, 12> kActuatorsScalarKeys = {{
    {&kReplyBytes, true, [](ActuatorsConfig& c, double v) { c.reply_bytes = std::size_t(v); }},
    {&kReplyCanId, true, [](ActuatorsConfig& c, double v) { c.reply_can_id = std::uint32_t(v); }},
    {&kBitrate, false, [](ActuatorsConfig& c, double v) { c.bitrate_bps = v; }},
    {&kMaxBusLoad, false, [](ActuatorsConfig& c, double v) { c.max_bus_load = v; }},
    {&kArmingTimeout, true,
     [](ActuatorsConfig& c, double v) { c.arming_timeout_ticks = std::uint32_t(v); }},
    {&kFeedbackTimeout, true,
     [](ActuatorsConfig& c, double v) { c.feedback_timeout_ticks = std::uint32_t(v); }},
    {&kJointRangeMargin, false,
     [](ActuatorsConfig& c, double v) { c.joint_range_margin_rad = float(v); }},
    {&kEncoderStuckReplies, true,
     [](ActuatorsConfig& c, double v) { c.encoder_stuck_replies = std::uint32_t(v); }},
    {&kEncoderStuckVelocity, false,
     [](ActuatorsConfig& c, double v) { c.encoder_stuck_velocity_rad_s = float(v); }},
    {&kRejectedFeedbackTicks, true,
     [](ActuatorsConfig& c, double v) { c.rejected_feedback_ticks = std::uint32_t(v); }},
    {&kBadSyncFrames, true,
     [](ActuatorsConfig& c, double v) { c.bad_sync_frames = std::uint32_t(v); }},
    {&kEarlySyncFraction, false,
     [](ActuatorsConfig& c, double v) { c.early_sync_fraction = v; }},
}};

// Reads the file's values into a config, keeping the first problem.
class ActuatorsFileParser {
 public:
  explicit ActuatorsFileParser(std::string_view text) : reader_(text) {}

  ActuatorsFileResult parse(ActuatorsConfig& config) {
    config = ActuatorsConfig{};
    bool format_seen = false;
    bool version_seen = false;
    std::string_view key;
    if (reader_.begin_object()) {
      while (ok() && reader_.next_member(key)) {
        if (key == "format") {
          std::string_view format;
          if (reader_.read_string(format) && format != kActuatorsFormat) {
            refuse("format", "must be \"ep-actuators\"");
          }
          format_seen = true;
        } else if (key == "version") {
          read_version();
          version_seen = true;
        } else if (key == "ranges") {
          read_ranges(config.ranges);
        } else if (key == "bus_of_joint") {
          read_buses(config.bus_of_joint);
        } else if (key == "zero_offset_rad") {
          read_offsets(config.zero_offset_rad);
        } else {
          read_scalar(key, config);
        }
      }
      if (ok()) reader_.finish();
    }
    if (ok() && reader_.failed()) refuse_syntax();
    if (ok() && (!format_seen || !version_seen)) {
      refuse("format", "the file must have \"format\": \"ep-actuators\" and \"version\": 2");
    }
    if (ok() && config.reply_bytes != 6 && config.reply_bytes != 8) {
      refuse("reply_bytes", "must be 6 or 8");
    }
    if (ok() && config.reply_can_id == kSyncCanId) {
      refuse("reply_can_id", "must not be SYNC's id 0x080 (128)");
    }
    return result_;
  }

 private:
  bool ok() const { return result_.ok; }

  void refuse(std::string_view key, const char* problem) {
    if (!result_.ok) return;
    result_.ok = false;
    result_.offset = reader_.offset();
    std::snprintf(result_.message.data(), result_.message.size(), "%.*s: %s", int(key.size()),
                  key.data(), problem);
  }

  void refuse_syntax() {
    result_.ok = false;
    result_.offset = reader_.error_offset();
    std::snprintf(result_.message.data(), result_.message.size(), "not valid JSON: %s at byte %zu",
                  reader_.error(), reader_.error_offset());
  }

  bool number(std::string_view key, double& value) {
    if (reader_.peek() != util::JsonReader::Kind::number) {
      refuse(key, "must be a number");
      return false;
    }
    return reader_.read_number(value);
  }

  void read_version() {
    double version = 0;
    if (!number("version", version)) return;
    if (version == 1) {
      refuse("version",
             "version 1 is no longer read: the motors' no-load speed now comes from the weights "
             "file (format 2); remove \"no_load_speed_rad_s\" and set \"version\": 2");
    } else if (version != kActuatorsFileVersion) {
      refuse("version", "must be 2 (this program reads version 2 actuators files)");
    }
  }

  void read_scalar(std::string_view key, ActuatorsConfig& config) {
    for (const ActuatorsScalarKey& scalar : kActuatorsScalarKeys) {
      if (scalar.parameter->key != key) continue;
      double value = 0;
      if (!number(key, value)) return;
      const ActuatorParameter& parameter = *scalar.parameter;
      if (!(value >= parameter.min && value <= parameter.max) ||
          (scalar.integer && value != std::floor(value))) {
        std::array<char, 96> problem{};
        std::snprintf(problem.data(), problem.size(), "must be %s from %g to %g %.*s",
                      scalar.integer ? "an integer" : "a number", parameter.min, parameter.max,
                      int(parameter.unit.size()), parameter.unit.data());
        refuse(key, problem.data());
        return;
      }
      scalar.assign(config, value);
      return;
    }
    refuse(key, key == kNoLoadSpeed.key ? "unknown key: the no-load speed now comes from the "
                                          "weights file"
                                        : "unknown key");
  }

  // [min, max] with min < max.
  void read_range(std::string_view key, ValueRange& range) {
    double values[2] = {0, 0};
    if (!read_list(key, values, 2, "must be [min, max]")) return;
    if (!(values[0] < values[1])) {
      refuse(key, "must have min < max");
      return;
    }
    range = {float(values[0]), float(values[1])};
  }

  void read_ranges(ActuatorRanges& ranges) {
    if (!reader_.begin_object()) {
      refuse("ranges", "must be an object");
      return;
    }
    struct Named {
      std::string_view key;
      ValueRange* range;
    };
    const std::array<Named, 5> named = {{{"ranges.position_rad", &ranges.position_rad},
                                         {"ranges.velocity_rad_s", &ranges.velocity_rad_s},
                                         {"ranges.kp", &ranges.kp},
                                         {"ranges.kd", &ranges.kd},
                                         {"ranges.torque_nm", &ranges.torque_nm}}};
    std::string_view key;
    while (ok() && reader_.next_member(key)) {
      const Named* found = nullptr;
      for (const Named& entry : named) {
        if (entry.key.substr(7) == key) found = &entry;
      }
      if (found == nullptr) {
        std::array<char, 64> full{};
        std::snprintf(full.data(), full.size(), "ranges.%.*s", int(key.size()), key.data());
        refuse(full.data(), "unknown key");
        return;
      }
      read_range(found->key, *found->range);
    }
  }

  // Exactly `count` numbers in an array.
  bool read_list(std::string_view key, double* values, std::size_t count, const char* shape) {
    if (reader_.peek() != util::JsonReader::Kind::array || !reader_.begin_array()) {
      refuse(key, shape);
      return false;
    }
    std::size_t seen = 0;
    while (ok() && reader_.next_element()) {
      double value = 0;
      if (!number(key, value)) return false;
      if (seen < count) values[seen] = value;
      ++seen;
    }
    if (ok() && !reader_.failed() && seen != count) refuse(key, shape);
    return ok() && !reader_.failed();
  }

  void read_buses(std::array<int, robot::kActuatedJointCount>& buses) {
    double values[robot::kActuatedJointCount] = {};
    if (!read_list("bus_of_joint", values, buses.size(), kSixValues)) return;
    for (std::size_t joint = 0; joint < buses.size(); ++joint) {
      if (!(values[joint] >= 0 && values[joint] <= 7) || values[joint] != std::floor(values[joint])) {
        refuse("bus_of_joint", "entries must be bus indices 0 .. 7");
        return;
      }
      buses[joint] = int(values[joint]);
    }
  }

  void read_offsets(std::array<float, robot::kActuatedJointCount>& offsets) {
    double values[robot::kActuatedJointCount] = {};
    if (!read_list("zero_offset_rad", values, offsets.size(), kSixValues)) return;
    for (std::size_t joint = 0; joint < offsets.size(); ++joint) {
      offsets[joint] = float(values[joint]);
    }
  }

  static constexpr const char* kSixValues =
      "must list 6 values (hip_l knee_l ankle_l hip_r knee_r ankle_r)";

  util::JsonReader reader_;
  ActuatorsFileResult result_;
};

}  // namespace detail

// Parses an actuators file's text into `config` (the defaults for keys it leaves out). On a
// problem `config` is not to be used and the result names the key.
inline ActuatorsFileResult parse_actuators_file(std::string_view text, ActuatorsConfig& config) {
  return detail::ActuatorsFileParser(text).parse(config);
}

}  // namespace ep::motor
