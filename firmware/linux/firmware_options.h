// ep-firmware's command line: the option table (shared/util/option_spec.h, as ep and ep-hil
// declare theirs), the usage text printed from it, and the options it gives.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/linux/control_loop.h"
#include "firmware/linux/realtime.h"

namespace ep::firmware {

struct FirmwareOptions {
  std::string weights;
  std::vector<std::string> interfaces;
  TickSource tick = TickSource::timer;
  std::optional<std::string> actuators;
  std::optional<std::string> key;
  RealtimeRequest realtime;
  std::uint64_t max_ticks = 0;  // 0: no limit
  double status_every_s = 1.0;
  bool dds = true;
  int dds_domain = 0;
  std::optional<std::string> dds_profile;
  std::optional<std::string> plan;
  bool help = false;     // --help: print usage_text() and exit 0
  bool version = false;  // --version
};

// The command line -> the options. Throws FirmwareError naming the option for an unknown
// option, a missing or out-of-range value, or a missing --weights or --can.
FirmwareOptions parse_firmware_options(int argc, const char* const* argv);

// What --help prints: the usage, what the program does, and every option from the table.
std::string usage_text();

}  // namespace ep::firmware
