// `ep telemetry [--domain N] [--csv FILE] [--count N]`: reads the firmware's DDS telemetry
// (rt/ep/telemetry and rt/ep/joint_states) and prints it, or records it as CSV; says once which
// firmware publishes it (rt/ep/firmware_info).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "host/cli/commands.h"
#include "host/cli/stop_signal.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/telemetry/telemetry_subscriber.h"
#include "shared/robot/robot_layout.h"
#include "shared/telemetry/telemetry_topics.h"
#include "shared/util/exit_status.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    integer_option("domain", "N", "DDS domain (the firmware's --dds-domain).", 0,
                   telemetry::kLargestDomain, telemetry::kDefaultDomain),
    text_option("csv", "FILE",
                "Record every sample to FILE as CSV (written when the command ends)."),
    integer_option("count", "N", "Stop after N telemetry samples.", 1, util::kLargestExactInteger),
    real_option("timeout", "S", "s",
                "Give up after S seconds (exit status 3 if --count was not reached).", 0.0, 1e9,
                true),
    text_option("dds-profile", "FILE",
                "Fast DDS XML profiles; the participant profile \"ep_telemetry\" is used (e.g. "
                "DDS Security)."),
};

constexpr CommandSpec kCommand{
    "telemetry",
    "Usage: ep telemetry [--domain N] [--csv FILE] [--count N] [--timeout S]\n"
    "                    [--dds-profile FILE.xml]\n\n"
    "Subscribes to the firmware's telemetry over DDS: ep_msgs/Telemetry on rt/ep/telemetry\n"
    "(state, fault cause, overruns, jitter, neuron, joints, commanded torques) and\n"
    "sensor_msgs/JointState on rt/ep/joint_states. Prints a line per sample, or with --csv\n"
    "records them; which firmware publishes (its rt/ep/firmware_info: version, source\n"
    "revision, file formats) and a summary go to stderr. Stops at --count, --timeout or\n"
    "Ctrl-C.\n"
    "Exit status: 0 done, 2 bad input, 3 timed out before --count samples.\n",
    kOptions,
    {},
    0,
    ""};

// "ep-firmware 0.1.0 (source v0.1.0-12-gabc), weights formats 2, actuators format 2".
std::string firmware_description(const telemetry::FirmwareInfoRecord& info) {
  std::string formats;
  for (const std::uint16_t format : info.weights_format_versions) {
    formats += (formats.empty() ? "" : ", ") + std::to_string(format);
  }
  return "ep-firmware " + info.package_version + " (source " + info.source_revision +
         "), weights formats " + formats + ", actuators format " +
         std::to_string(info.actuators_format_version);
}

std::string csv_header() {
  std::string header =
      "stamp_ns,tick,state,safe_cause,mode,overruns,jitter_ns,neuron_activation,saturated_joints,"
      "telemetry_dropped,ignored_frames,implausible_replies,duplicate_replies,bad_sync_frames,"
      "early_syncs,foreign_commands";
  for (const char* quantity :
       {"angle_rad", "velocity_rad_s", "measured_torque_nm", "commanded_torque_nm"}) {
    for (const std::string_view joint : robot::kActuatedJointNames) {
      header += "," + std::string(quantity) + "_" + std::string(joint);
    }
  }
  return header + "\n";
}

std::string csv_row(const telemetry::TelemetryRecord& record) {
  char text[240];
  std::snprintf(text, sizeof text, "%lld,%llu,%s,%s,%s,%u,%d,%.6g,%u,%llu,%u,%u,%u,%u,%u,%u",
                (long long)record.stamp_ns, (unsigned long long)record.tick,
                record.state_name.c_str(), record.safe_cause_name.c_str(), record.mode_name.c_str(),
                record.overruns, record.jitter_ns, double(record.neuron_activation),
                unsigned(record.saturated_joints), (unsigned long long)record.telemetry_dropped,
                record.not_believed.ignored_frames, record.not_believed.implausible_replies,
                record.not_believed.duplicate_replies, record.not_believed.bad_sync_frames,
                record.not_believed.early_syncs, record.not_believed.foreign_commands);
  std::string row = text;
  for (const auto* values : {&record.angle_rad, &record.velocity_rad_s, &record.measured_torque_nm,
                             &record.commanded_torque_nm}) {
    for (const float value : *values) {
      std::snprintf(text, sizeof text, ",%.6g", double(value));
      row += text;
    }
  }
  return row + "\n";
}

// The frames the firmware did not believe, the kinds that occurred: "" on a clean bus.
std::string bus_faults(const telemetry::TelemetryRecord& record) {
  const telemetry::NotBelievedCounts& not_believed = record.not_believed;
  const std::pair<std::uint32_t, const char*> counts[] = {
      {not_believed.implausible_replies, "implausible replies"},
      {not_believed.duplicate_replies, "duplicate replies"},
      {not_believed.bad_sync_frames, "bad SYNC frames"},
      {not_believed.early_syncs, "early SYNCs"},
      {not_believed.foreign_commands, "foreign commands"},
      {not_believed.ignored_frames, "ignored frames"}};
  std::string text;
  for (const auto& [count, name] : counts) {
    if (count == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + name;
  }
  return text;
}

void print_record(const telemetry::TelemetryRecord& record) {
  std::printf("tick %llu %s (%s) cause %s overruns %u jitter %.1f us neuron %.3f torque [N m]",
              (unsigned long long)record.tick, record.state_name.c_str(), record.mode_name.c_str(),
              record.safe_cause_name.c_str(), record.overruns, record.jitter_ns / 1000.0,
              double(record.neuron_activation));
  for (const float torque : record.commanded_torque_nm) std::printf(" %.2f", double(torque));
  if (const std::string faults = bus_faults(record); !faults.empty()) {
    std::printf(" bus: %s", faults.c_str());
  }
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int run_telemetry(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  telemetry::SubscriberOptions options;
  options.domain = int(parsed.integer("domain"));
  if (const std::string* profile = parsed.value("dds-profile")) options.profile_path = *profile;
  std::optional<unsigned long long> count;
  if (parsed.given("count")) count = (unsigned long long)parsed.integer("count");
  std::optional<double> timeout_s;
  if (parsed.given("timeout")) timeout_s = parsed.real("timeout");
  std::unique_ptr<AtomicFile> csv;
  if (const std::string* path = parsed.value("csv")) {
    require_output_file("--csv", *path);
    csv = std::make_unique<AtomicFile>(*path);
    csv->append(csv_header());
  }

  const std::atomic<bool>& stop = install_stop_handlers();
  telemetry::TelemetrySubscriber subscriber(options);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point give_up =
      timeout_s ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(*timeout_s))
                : Clock::time_point::max();
  unsigned long long received = 0, missing = 0;
  std::optional<telemetry::TelemetryRecord> first, last;
  bool firmware_told = false;
  while (!stop.load() && (!count || received < *count) && Clock::now() < give_up) {
    std::optional<telemetry::TelemetryRecord> record =
        subscriber.next(std::chrono::milliseconds(100));
    if (!firmware_told) {
      if (const std::optional<telemetry::FirmwareInfoRecord> info = subscriber.firmware_info()) {
        std::fprintf(stderr, "ep telemetry: from %s\n", firmware_description(*info).c_str());
        firmware_told = true;
      }
    }
    if (!record) continue;
    ++received;
    if (last && record->tick > last->tick + 1) missing += record->tick - last->tick - 1;
    if (csv) {
      csv->append(csv_row(*record));
    } else {
      print_record(*record);
    }
    if (!first) first = record;
    last = std::move(record);
  }
  if (csv) csv->commit();
  if (last) {
    std::fprintf(stderr,
                 "ep telemetry: %llu samples on domain %d, ticks %llu..%llu (%llu missing), %llu "
                 "joint states; last %s (cause %s); frames not believed: %s%s%s\n",
                 received, options.domain, (unsigned long long)first->tick,
                 (unsigned long long)last->tick, missing,
                 (unsigned long long)subscriber.joint_states_received(), last->state_name.c_str(),
                 last->safe_cause_name.c_str(),
                 bus_faults(*last).empty() ? "none" : bus_faults(*last).c_str(),
                 csv ? ", recorded to " : "", csv ? parsed.value("csv")->c_str() : "");
  } else {
    std::fprintf(stderr, "ep telemetry: no samples on domain %d (%d writers matched)\n",
                 options.domain, subscriber.matched_writers());
  }
  // A timeout before --count, or with no --count before any sample: stopped early.
  if ((count && received < *count) || (!count && received == 0)) return util::kExitStopped;
  return 0;
}

}  // namespace ep::cli
