// A recording of the bus in candump's log format (candump -L), which canplayer replays:
//   (1700000000.123456) vcan0 123#DEADBEEF
// Lockstep runs are stamped with their virtual time (tick x control period, plus a microsecond
// per frame within a tick), so a replay at real speed shows the bus as a real robot would.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "host/common/atomic_file.h"

namespace ep {

class CandumpLog {
 public:
  // Throws InputError when the file cannot be created. Written atomically by finish().
  CandumpLog(const std::filesystem::path& path, std::string interface);

  void frame(double time_s, std::uint32_t id, std::span<const std::uint8_t> data);
  std::uint64_t frames() const { return frames_; }
  void finish();

 private:
  AtomicFile file_;
  std::string interface_;
  std::string buffer_;
  std::uint64_t frames_ = 0;
};

}  // namespace ep
