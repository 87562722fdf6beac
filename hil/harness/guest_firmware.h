// The firmware run in the VM by the tunnel's agent (hil/tunnel/guest_agent.cpp): started, asked
// to stop and waited for through the tunnel; its output goes to a log both sides see.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "hil/harness/firmware_under_test.h"
#include "hil/tunnel/tunnel_bus.h"

namespace ep::hil {

class GuestFirmware final : public FirmwareUnderTest {
 public:
  // Throws InputError when the tunnel cannot carry the start.
  GuestFirmware(tunnel::TunnelBus& bus, const std::filesystem::path& program,
                const std::vector<std::string>& arguments, const std::filesystem::path& log_path,
                int dds_domain);
  ~GuestFirmware() override;

  std::optional<int> poll() override;
  void request_stop() override;
  int stop(std::chrono::milliseconds grace) override;
  const std::string& command_line() const override { return command_line_; }

 private:
  tunnel::TunnelBus& bus_;
  std::string command_line_;
};

}  // namespace ep::hil
