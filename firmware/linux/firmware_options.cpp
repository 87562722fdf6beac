#include "firmware/linux/firmware_options.h"

#include <algorithm>
#include <iterator>
#include <string_view>

#include "firmware/linux/firmware_error.h"
#include "shared/telemetry/telemetry_topics.h"
#include "shared/util/option_spec.h"

namespace ep::firmware {
namespace {

using util::flag_option;
using util::integer_option;
using util::OptionSpec;
using util::text_option;

constexpr std::string_view kUsageHead =
    "Usage: ep-firmware --weights FILE.epw --can IFACE[,IFACE...] [--tick timer|sync]\n"
    "                   [--actuators FILE.json] [--dds-domain N] [--dds-profile FILE.xml]\n"
    "                   [--no-dds] [--key signing.pub] [--priority N] [--cpu N]\n"
    "                   [--max-ticks N] [--status-every S] [--calibrate PLAN.json]\n"
    "       ep-firmware --version | --help\n\n"
    "Runs the controller in the weights file at its control period: BOOT (weights verified)\n"
    "-> ARMING (motors enter motor mode) -> RUN; any fault -> SAFE (zero torque, exit motor\n"
    "mode, the cause is reported), including a bus that says what a healthy one cannot:\n"
    "implausible or duplicate replies, a bad SYNC or a second SYNC producer, another master's\n"
    "commands. SIGTERM/SIGINT stop the same way and exit; SIGHUP reloads\n"
    "the weights file between ticks when it is compatible, else keeps the running one.\n"
    "With --calibrate, RUN plays a calibration plan on the robot on its stand instead of the\n"
    "controller (every check and SAFE cause as in RUN; the weights bound its torques and\n"
    "joint ranges), then stops the motors and exits 0.\n\n";

constexpr std::string_view kUsageTail =
    "\nExit status: 0 stopped on request or the plan played out, 2 bad input or missing device,\n"
    "3 stopped after a fault.\n";

constexpr OptionSpec kOptions[] = {
    text_option("weights", "FILE.epw", "Controller weights from ep export (required)."),
    text_option("can", "LIST",
                "SocketCAN interfaces, e.g. can0 or can0,can1 (the actuators file's bus_of_joint "
                "says which motor is on which; required)."),
    text_option("tick", "timer|sync",
                "timer: an absolute-deadline timer; sync: one tick per SYNC (an empty frame on "
                "id 0x080) from the bus, for a plant in lockstep.",
                "timer"),
    text_option("actuators", "FILE",
                "How the motors are fitted: buses, mounting, the drivers' MIT ranges and timing "
                "(JSON; see shared/motor/actuators_file.h); default AK80-6-class. Its ranges must "
                "carry the weights' peak torque, no-load speed and joint ranges, or the program "
                "exits 2."),
    integer_option("dds-domain", "N",
                   "Publish telemetry on this DDS domain: JointState on rt/ep/joint_states, "
                   "ep_msgs/Telemetry on rt/ep/telemetry, ep_msgs/FirmwareInfo once on "
                   "rt/ep/firmware_info.",
                   0, telemetry::kLargestDomain, telemetry::kDefaultDomain),
    text_option("dds-profile", "FILE",
                "Fast DDS XML profiles; the participant profile \"ep_firmware\" is used (e.g. "
                "DDS Security: firmware/linux/deploy/dds-security)."),
    flag_option("no-dds", "No DDS telemetry (status lines on stderr only)."),
    text_option("key", "FILE", "Require weights signed by this key (ep keygen's signing.pub)."),
    integer_option("priority", "N", "SCHED_FIFO priority of the loop; 0: none.", 0, 99,
                   RealtimeRequest{}.priority),
    integer_option("cpu", "N", "Pin the loop to CPU N (default: no pinning).", 0, 1023),
    integer_option("max-ticks", "N", "Stop after N ticks (tests).", 1, util::kLargestExactInteger),
    text_option("calibrate", "PLAN",
                "Play this calibration plan (ep calibration-plan) in RUN; a plan whose control "
                "period, torques or joint references the weights do not allow is refused (exit "
                "2, naming the field)."),
    util::with_unit(
        integer_option("status-every", "S", "Time between status lines on stderr.", 1, 3600, 1),
        "s"),
    flag_option("version",
                "The package version, source revision and the file formats this program reads "
                "(also published once on rt/ep/firmware_info)."),
    flag_option("help", "This text."),
};

const OptionSpec* find_option(std::string_view name) {
  const auto found = std::find_if(std::begin(kOptions), std::end(kOptions),
                                  [name](const OptionSpec& option) { return option.name == name; });
  return found == std::end(kOptions) ? nullptr : &*found;
}

std::vector<std::string> split_interfaces(const std::string& list) {
  std::vector<std::string> interfaces;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    std::string interface =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (interface.empty()) throw FirmwareError("--can has an empty interface name");
    interfaces.push_back(std::move(interface));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return interfaces;
}

double number(const OptionSpec& option, const std::string& text) {
  const util::OptionValue value = util::parse_option_value(option, text);
  if (value.problem != util::OptionProblem::none) {
    std::string message;
    util::write_option_problem([&message](std::string_view piece) { message += piece; }, option,
                               value.problem, text);
    throw FirmwareError(message);
  }
  return value.number;
}

}  // namespace

std::string usage_text() {
  std::string text(kUsageHead);
  text += "Options:\n";
  for (const OptionSpec& option : kOptions) {
    util::write_option_help([&text](std::string_view piece) { text += piece; }, option);
  }
  text += kUsageTail;
  return text;
}

FirmwareOptions parse_firmware_options(int argc, const char* const* argv) {
  FirmwareOptions options;
  options.dds_domain = int(find_option("dds-domain")->default_number);
  options.status_every_s = find_option("status-every")->default_number;
  bool dds_domain_given = false;
  for (int index = 1; index < argc; ++index) {
    const std::string_view argument = argv[index];
    if (argument == "-h") {
      options.help = true;
      return options;
    }
    const OptionSpec* option =
        argument.starts_with("--") ? find_option(argument.substr(2)) : nullptr;
    if (!option) {
      throw FirmwareError(argument.starts_with("--")
                              ? "unknown option '" + std::string(argument) + "' (see --help)"
                              : "unexpected argument '" + std::string(argument) + "' (see --help)");
    }
    const std::string_view name = option->name;
    if (option->kind == util::OptionKind::flag) {
      if (name == "help") options.help = true;
      if (name == "version") options.version = true;
      if (name == "no-dds") options.dds = false;
      if (options.help || options.version) return options;
      continue;
    }
    const bool next_is_option = index + 1 < argc &&
                                std::string_view(argv[index + 1]).starts_with("--") &&
                                find_option(std::string_view(argv[index + 1]).substr(2)) != nullptr;
    if (index + 1 >= argc || next_is_option) {
      throw FirmwareError("option '" + std::string(argument) + "' needs a value (see --help)");
    }
    const std::string value = argv[++index];
    if (name == "weights") {
      options.weights = value;
    } else if (name == "can") {
      options.interfaces = split_interfaces(value);
    } else if (name == "tick") {
      if (value != "timer" && value != "sync") {
        throw FirmwareError("--tick expects timer or sync, got '" + value + "'");
      }
      options.tick = value == "sync" ? TickSource::sync : TickSource::timer;
    } else if (name == "actuators") {
      options.actuators = value;
    } else if (name == "dds-domain") {
      options.dds_domain = int(number(*option, value));
      dds_domain_given = true;
    } else if (name == "dds-profile") {
      options.dds_profile = value;
    } else if (name == "key") {
      options.key = value;
    } else if (name == "priority") {
      options.realtime.priority = int(number(*option, value));
    } else if (name == "cpu") {
      options.realtime.cpu = int(number(*option, value));
    } else if (name == "max-ticks") {
      options.max_ticks = std::uint64_t(number(*option, value));
    } else if (name == "calibrate") {
      options.plan = value;
    } else if (name == "status-every") {
      options.status_every_s = number(*option, value);
    }
  }
  if (options.weights.empty()) throw FirmwareError("--weights FILE.epw is required");
  if (options.interfaces.empty()) throw FirmwareError("--can IFACE is required");
#ifndef EP_HAVE_DDS
  if (options.dds_profile || dds_domain_given) {
    throw FirmwareError(std::string(options.dds_profile ? "--dds-profile" : "--dds-domain") +
                        ": this ep-firmware was built without DDS telemetry (Fast DDS was not "
                        "found at build time)");
  }
  options.dds = false;
#else
  (void)dds_domain_given;
#endif
  return options;
}

}  // namespace ep::firmware
