// The firmware under test as a separate, unmodified program (the HIL harness never links it):
// started with its command line, its output captured to a log file, stopped with SIGTERM as a
// robot's service manager would.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hil/harness/firmware_under_test.h"

namespace ep::hil {

class FirmwareProcess final : public FirmwareUnderTest {
 public:
  // Starts `program` with `arguments`; stdout and stderr go to `log_path`. Throws InputError
  // when it cannot be started (missing or not executable).
  FirmwareProcess(const std::filesystem::path& program, const std::vector<std::string>& arguments,
                  const std::filesystem::path& log_path);
  ~FirmwareProcess() override;
  FirmwareProcess(const FirmwareProcess&) = delete;
  FirmwareProcess& operator=(const FirmwareProcess&) = delete;

  // The exit status once it has exited (nullopt while it runs); a signal gives 128 + signal.
  std::optional<int> poll() override;
  // SIGTERM, without waiting (a service manager's stop); nothing once it has exited.
  void request_stop() override;
  // SIGTERM, then waits up to `grace`; SIGKILL after that. Returns the exit status.
  int stop(std::chrono::milliseconds grace) override;
  // The command line, for reports.
  const std::string& command_line() const override { return command_line_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string command_line_;
};

}  // namespace ep::hil
