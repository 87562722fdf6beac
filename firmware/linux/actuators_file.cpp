#include "firmware/linux/actuators_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "firmware/linux/firmware_error.h"

namespace ep::firmware {
namespace {

using nlohmann::json;

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& what) {
  throw FirmwareError("actuators file '" + path.string() + "': " + what);
}

double number(const json& value, const std::filesystem::path& path, const std::string& key) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) refuse(path, key + " must be a number");
  return value.get<double>();
}

std::uint32_t positive_count(const json& value, const std::filesystem::path& path,
                             const std::string& key) {
  if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > 1000000) {
    refuse(path, key + " must be an integer from 1 to 1000000");
  }
  return std::uint32_t(value.get<long long>());
}

template <typename Value>
std::array<Value, robot::kActuatedJointCount> per_joint(const json& value,
                                                        const std::filesystem::path& path,
                                                        const std::string& key) {
  if (!value.is_array() || value.size() != std::size_t(robot::kActuatedJointCount)) {
    refuse(path, key + " must list 6 values (hip_l knee_l ankle_l hip_r knee_r ankle_r)");
  }
  std::array<Value, robot::kActuatedJointCount> values{};
  for (std::size_t joint = 0; joint < values.size(); ++joint) {
    values[joint] = Value(number(value[joint], path, key));
  }
  return values;
}

motor::ValueRange range(const json& value, const std::filesystem::path& path,
                        const std::string& key) {
  if (!value.is_array() || value.size() != 2) refuse(path, key + " must be [min, max]");
  const motor::ValueRange result{float(number(value[0], path, key)),
                                 float(number(value[1], path, key))};
  if (!(result.min < result.max)) refuse(path, key + " must have min < max");
  return result;
}

}  // namespace

FirmwareConfig read_actuators_file(const std::filesystem::path& path) {
  std::ifstream stream(path);
  if (!stream) throw FirmwareError("cannot read actuators file '" + path.string() + "'");
  json document;
  try {
    document = json::parse(stream);
  } catch (const json::parse_error& error) {
    refuse(path, std::string("not valid JSON: ") + error.what());
  }
  if (!document.is_object()) refuse(path, "must be a JSON object");
  if (document.value("format", "") != "ep-actuators" || document.value("version", 0) != 1) {
    refuse(path, "must have \"format\": \"ep-actuators\" and \"version\": 1");
  }
  FirmwareConfig config;
  const std::set<std::string> known = {
      "format", "version", "ranges", "reply_bytes", "reply_can_id", "bitrate_bps", "bus_of_joint",
      "zero_offset_rad", "no_load_speed_rad_s", "arming_timeout_ticks",
      "feedback_timeout_ticks", "joint_range_margin_rad", "max_bus_load",
      "encoder_stuck_replies", "encoder_stuck_velocity_rad_s"};
  for (const auto& [key, value] : document.items()) {
    if (!known.contains(key)) refuse(path, "unknown key '" + key + "'");
    if (key == "ranges") {
      if (!value.is_object()) refuse(path, "ranges must be an object");
      for (const auto& [name, item] : value.items()) {
        if (name == "position_rad") config.ranges.position_rad = range(item, path, "ranges." + name);
        else if (name == "velocity_rad_s") config.ranges.velocity_rad_s = range(item, path, "ranges." + name);
        else if (name == "kp") config.ranges.kp = range(item, path, "ranges." + name);
        else if (name == "kd") config.ranges.kd = range(item, path, "ranges." + name);
        else if (name == "torque_nm") config.ranges.torque_nm = range(item, path, "ranges." + name);
        else refuse(path, "unknown key 'ranges." + name + "'");
      }
    } else if (key == "reply_bytes") {
      const double bytes = number(value, path, key);
      if (bytes != 6 && bytes != 8) refuse(path, "reply_bytes must be 6 or 8");
      config.reply_bytes = std::size_t(bytes);
    } else if (key == "reply_can_id") {
      const double id = number(value, path, key);
      if (!(id >= 0 && id <= 0x7FF) || id != std::floor(id) || id == 0x080) {
        refuse(path, "reply_can_id must be a standard id 0 .. 2047 other than SYNC's 128");
      }
      config.reply_can_id = std::uint32_t(id);
    } else if (key == "bitrate_bps") {
      config.bitrate_bps = number(value, path, key);
      if (!(config.bitrate_bps >= 10000 && config.bitrate_bps <= 1000000)) {
        refuse(path, "bitrate_bps must be 10000 .. 1000000 (classic CAN)");
      }
    } else if (key == "bus_of_joint") {
      const auto buses = per_joint<double>(value, path, key);
      for (std::size_t joint = 0; joint < buses.size(); ++joint) {
        if (buses[joint] < 0 || buses[joint] > 7 || buses[joint] != std::floor(buses[joint])) {
          refuse(path, "bus_of_joint entries must be bus indices 0 .. 7");
        }
        config.bus_of_joint[joint] = int(buses[joint]);
      }
    } else if (key == "zero_offset_rad") {
      config.zero_offset_rad = per_joint<float>(value, path, key);
    } else if (key == "no_load_speed_rad_s") {
      config.no_load_speed_rad_s = per_joint<float>(value, path, key);
      for (const float speed : config.no_load_speed_rad_s) {
        if (!(speed > 0.0f)) refuse(path, "no_load_speed_rad_s must be positive");
      }
    } else if (key == "arming_timeout_ticks") {
      config.arming_timeout_ticks = positive_count(value, path, key);
    } else if (key == "feedback_timeout_ticks") {
      config.feedback_timeout_ticks = positive_count(value, path, key);
    } else if (key == "encoder_stuck_replies") {
      config.encoder_stuck_replies = positive_count(value, path, key);
    } else if (key == "encoder_stuck_velocity_rad_s") {
      config.encoder_stuck_velocity_rad_s = float(number(value, path, key));
      if (!(config.encoder_stuck_velocity_rad_s > 0.0f)) {
        refuse(path, "encoder_stuck_velocity_rad_s must be positive");
      }
    } else if (key == "joint_range_margin_rad") {
      config.joint_range_margin_rad = float(number(value, path, key));
      if (!(config.joint_range_margin_rad >= 0.0f)) refuse(path, "joint_range_margin_rad must be >= 0");
    } else if (key == "max_bus_load") {
      config.max_bus_load = number(value, path, key);
      if (!(config.max_bus_load > 0.0 && config.max_bus_load <= 1.0)) {
        refuse(path, "max_bus_load must be in (0, 1]");
      }
    }
  }
  return config;
}

}  // namespace ep::firmware
