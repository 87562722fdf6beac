// Reading a candump log (candump -L, as host/common/candump_log.h writes and canplayer replays):
//   (1700000000.123456) vcan0 123#DEADBEEF
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/can/can_socket.h"

namespace ep {

struct LoggedFrame {
  double time_s = 0;
  std::string interface;
  can::Frame frame;
};

// Throws InputError naming the file and line of anything that is not a classic data frame.
std::vector<LoggedFrame> read_candump_file(const std::filesystem::path& path);

}  // namespace ep
