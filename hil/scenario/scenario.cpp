#include "hil/scenario/scenario.h"

#include <set>

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "shared/robot/robot_layout.h"

namespace ep::hil {
namespace {

using nlohmann::json;

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& why) {
  throw InputError("scenario '" + path.string() + "': " + why);
}

void check_keys(const json& object, const std::set<std::string>& known,
                const std::filesystem::path& path, const std::string& where) {
  if (!object.is_object()) refuse(path, where + " must be a JSON object");
  for (const auto& [key, value] : object.items()) {
    if (!known.contains(key)) refuse(path, "unknown key '" + where + key + "'");
  }
}

long long integer(const json& value, const std::filesystem::path& path, const std::string& key,
                  long long low, long long high) {
  if (!value.is_number_integer() || value.get<long long>() < low || value.get<long long>() > high) {
    refuse(path, key + " must be an integer from " + std::to_string(low) + " to " +
                     std::to_string(high));
  }
  return value.get<long long>();
}

double real(const json& value, const std::filesystem::path& path, const std::string& key,
            double low, double high) {
  if (!value.is_number() || !(value.get<double>() >= low && value.get<double>() <= high)) {
    refuse(path, key + " must be a number from " + std::to_string(low) + " to " +
                     std::to_string(high));
  }
  return value.get<double>();
}

int joint_index(const json& value, const std::filesystem::path& path, const std::string& key) {
  if (value.is_string()) {
    for (std::size_t joint = 0; joint < robot::kActuatedJointNames.size(); ++joint) {
      if (robot::kActuatedJointNames[joint] == value.get<std::string>()) return int(joint);
    }
  }
  refuse(path, key + " must name a joint: hip_l knee_l ankle_l hip_r knee_r ankle_r");
}

Fault read_fault(const json& item, const std::filesystem::path& path, const std::string& where) {
  check_keys(item, {"type", "start_step", "joint", "rate", "ticks", "code", "frames"}, path, where);
  Fault fault;
  const std::string type = item.value("type", "");
  bool needs_joint = false;
  if (type == "frame_loss") {
    fault.type = FaultType::frame_loss;
    if (!item.contains("rate")) refuse(path, where + "rate is required for frame_loss");
    fault.rate = real(item["rate"], path, where + "rate", 0.0, 1.0);
  } else if (type == "delay") {
    fault.type = FaultType::delay;
    if (!item.contains("ticks")) refuse(path, where + "ticks is required for delay");
    fault.delay_ticks = int(integer(item["ticks"], path, where + "ticks", 1, 100));
  } else if (type == "silent_motor") {
    fault.type = FaultType::silent_motor;
    needs_joint = true;
  } else if (type == "motor_error") {
    fault.type = FaultType::motor_error;
    needs_joint = true;
    if (item.contains("code")) {
      fault.error_code = std::uint8_t(integer(item["code"], path, where + "code", 1, 255));
    }
  } else if (type == "stuck_encoder") {
    fault.type = FaultType::stuck_encoder;
    needs_joint = true;
  } else if (type == "bus_silence") {
    fault.type = FaultType::bus_silence;
  } else if (type == "bad_sync") {
    fault.type = FaultType::bad_sync;
  } else if (type == "second_sync") {
    fault.type = FaultType::second_sync;
  } else if (type == "spoofed_feedback") {
    fault.type = FaultType::spoofed_feedback;
    needs_joint = true;
  } else if (type == "duplicate_feedback") {
    fault.type = FaultType::duplicate_feedback;
    needs_joint = true;
  } else if (type == "foreign_master") {
    fault.type = FaultType::foreign_master;
  } else if (type == "flood") {
    fault.type = FaultType::flood;
    if (item.contains("frames")) {
      fault.frames = int(integer(item["frames"], path, where + "frames", 1, 100000));
    }
  } else if (type == "bus_noise") {
    fault.type = FaultType::bus_noise;
  } else {
    refuse(path, where + "type must be frame_loss, delay, silent_motor, motor_error, "
                         "stuck_encoder, bus_silence, bad_sync, second_sync, spoofed_feedback, "
                         "duplicate_feedback, foreign_master, flood or bus_noise");
  }
  if (item.contains("frames") && fault.type != FaultType::flood) {
    refuse(path, where + "frames applies only to flood");
  }
  if (item.contains("start_step")) {
    fault.start_step = int(integer(item["start_step"], path, where + "start_step", 0, 10000000));
  }
  if (needs_joint) {
    if (!item.contains("joint")) refuse(path, where + "joint is required for " + type);
    fault.joint = joint_index(item["joint"], path, where + "joint");
  } else if (item.contains("joint")) {
    refuse(path, where + "joint does not apply to " + type);
  }
  return fault;
}

}  // namespace

const char* fault_type_name(FaultType type) {
  switch (type) {
    case FaultType::frame_loss: return "frame_loss";
    case FaultType::delay: return "delay";
    case FaultType::silent_motor: return "silent_motor";
    case FaultType::motor_error: return "motor_error";
    case FaultType::stuck_encoder: return "stuck_encoder";
    case FaultType::bus_silence: return "bus_silence";
    case FaultType::bad_sync: return "bad_sync";
    case FaultType::second_sync: return "second_sync";
    case FaultType::spoofed_feedback: return "spoofed_feedback";
    case FaultType::duplicate_feedback: return "duplicate_feedback";
    case FaultType::foreign_master: return "foreign_master";
    case FaultType::flood: return "flood";
    case FaultType::bus_noise: return "bus_noise";
  }
  return "?";
}

bool is_rogue_fault(FaultType type) {
  switch (type) {
    case FaultType::bad_sync:
    case FaultType::second_sync:
    case FaultType::spoofed_feedback:
    case FaultType::duplicate_feedback:
    case FaultType::foreign_master:
    case FaultType::flood:
    case FaultType::bus_noise: return true;
    default: return false;
  }
}

Scenario nominal_scenario() {
  Scenario scenario;
  scenario.description = "a nominal walk, no faults";
  scenario.expect.min_distance_ratio = 0.9;
  return scenario;
}

Scenario read_scenario_file(const std::filesystem::path& path) {
  const json document = read_json_file(path);
  check_keys(document,
             {"format", "version", "name", "description", "control_steps", "seeds", "reply_bytes",
              "driver_timeout_ticks", "after_safe_ticks", "variations", "robot_seed",
              "calibration_plan", "foot_load_kg", "faults", "expect"},
             path, "");
  if (document.value("format", "") != "ep-hil-scenario" || document.value("version", 0) != 1) {
    refuse(path, "must have \"format\": \"ep-hil-scenario\" and \"version\": 1");
  }
  Scenario scenario = nominal_scenario();
  scenario.description.clear();
  if (document.contains("name")) {
    if (!document["name"].is_string()) refuse(path, "name must be a string");
    scenario.name = document["name"].get<std::string>();
  }
  if (document.contains("description")) {
    if (!document["description"].is_string()) refuse(path, "description must be a string");
    scenario.description = document["description"].get<std::string>();
  }
  if (document.contains("control_steps")) {
    scenario.control_steps = int(integer(document["control_steps"], path, "control_steps", 1, 10000000));
  }
  if (document.contains("seeds")) {
    const json& seeds = document["seeds"];
    if (!seeds.is_array() || seeds.empty()) refuse(path, "seeds must be a non-empty array");
    scenario.seeds.clear();
    for (const json& seed : seeds) {
      scenario.seeds.push_back(std::uint64_t(integer(seed, path, "seeds[]", 0, 1LL << 62)));
    }
  }
  if (document.contains("reply_bytes")) {
    scenario.reply_bytes = int(integer(document["reply_bytes"], path, "reply_bytes", 6, 8));
    if (*scenario.reply_bytes == 7) refuse(path, "reply_bytes must be 6 or 8");
  }
  if (document.contains("driver_timeout_ticks")) {
    scenario.driver_timeout_ticks =
        std::uint32_t(integer(document["driver_timeout_ticks"], path, "driver_timeout_ticks", 1, 100000));
  }
  if (document.contains("after_safe_ticks")) {
    scenario.after_safe_ticks =
        std::uint32_t(integer(document["after_safe_ticks"], path, "after_safe_ticks", 1, 100000));
  }
  if (document.contains("variations")) {
    if (!document["variations"].is_string()) refuse(path, "variations must be a file name");
    scenario.variations = path.parent_path() / document["variations"].get<std::string>();
    if (!document.contains("robot_seed")) refuse(path, "variations needs a robot_seed");
  }
  if (document.contains("robot_seed")) {
    if (!scenario.variations) refuse(path, "robot_seed needs a variations file");
    scenario.robot_seed = std::uint64_t(integer(document["robot_seed"], path, "robot_seed", 0, 1LL << 62));
  }
  if (document.contains("calibration_plan")) {
    if (!document["calibration_plan"].is_string()) refuse(path, "calibration_plan must be a file name");
    scenario.calibration_plan = path.parent_path() / document["calibration_plan"].get<std::string>();
  }
  if (document.contains("foot_load_kg")) {
    if (!scenario.calibration_plan) refuse(path, "foot_load_kg needs a calibration_plan (the stand)");
    scenario.foot_load_kg = real(document["foot_load_kg"], path, "foot_load_kg", 0.0, 20.0);
  }
  if (document.contains("faults")) {
    const json& faults = document["faults"];
    if (!faults.is_array()) refuse(path, "faults must be an array");
    for (std::size_t index = 0; index < faults.size(); ++index) {
      scenario.faults.push_back(
          read_fault(faults[index], path, "faults[" + std::to_string(index) + "]."));
    }
  }
  if (document.contains("expect")) {
    const json& expect = document["expect"];
    check_keys(expect, {"safe_cause", "safe_within_ticks", "min_distance_ratio", "min_distance_m"},
               path, "expect.");
    scenario.expect = Expectation{};
    if (expect.contains("safe_cause") && !expect["safe_cause"].is_null()) {
      if (!expect["safe_cause"].is_string()) refuse(path, "expect.safe_cause must be a string or null");
      scenario.expect.safe_cause = expect["safe_cause"].get<std::string>();
    }
    if (expect.contains("safe_within_ticks")) {
      scenario.expect.safe_within_ticks =
          int(integer(expect["safe_within_ticks"], path, "expect.safe_within_ticks", 0, 100000));
    }
    if (expect.contains("min_distance_ratio")) {
      scenario.expect.min_distance_ratio =
          real(expect["min_distance_ratio"], path, "expect.min_distance_ratio", 0.0, 10.0);
    }
    if (expect.contains("min_distance_m")) {
      scenario.expect.min_distance_m =
          real(expect["min_distance_m"], path, "expect.min_distance_m", -1000.0, 1000.0);
    }
  }
  for (const Fault& fault : scenario.faults) {
    if (fault.type == FaultType::motor_error && scenario.reply_bytes != 8) {
      refuse(path, "a motor_error fault needs \"reply_bytes\": 8 (6-byte replies carry no error "
                   "code)");
    }
  }
  return scenario;
}

}  // namespace ep::hil
