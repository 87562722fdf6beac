// The firmware the harness runs a seed against, wherever it runs: a process on this host
// (hil/harness/firmware_process.h) or in the VM behind the tunnel (hil/harness/guest_firmware.h).
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace ep::hil {

class FirmwareUnderTest {
 public:
  virtual ~FirmwareUnderTest() = default;
  // The exit status once it has exited (nullopt while it runs); a signal gives 128 + signal.
  virtual std::optional<int> poll() = 0;
  // SIGTERM, without waiting (a service manager's stop).
  virtual void request_stop() = 0;
  // SIGTERM, then waits up to `grace`; SIGKILL after that. Returns the exit status (-1 when it
  // can no longer be known: the tunnel to it failed).
  virtual int stop(std::chrono::milliseconds grace) = 0;
  // The command line, for reports.
  virtual const std::string& command_line() const = 0;
};

}  // namespace ep::hil
