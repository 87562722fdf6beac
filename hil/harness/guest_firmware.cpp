#include "hil/harness/guest_firmware.h"

#include <csignal>
#include <thread>

#include "host/common/input_error.h"

namespace ep::hil {

GuestFirmware::GuestFirmware(tunnel::TunnelBus& bus, const std::filesystem::path& program,
                             const std::vector<std::string>& arguments,
                             const std::filesystem::path& log_path, int dds_domain)
    : bus_(bus), command_line_(program.string()) {
  for (const std::string& argument : arguments) command_line_ += " " + argument;
  if (!bus_.start_firmware(program.string(), arguments, log_path, dds_domain)) {
    throw InputError("cannot start the firmware in the VM: " + bus_.failure());
  }
}

GuestFirmware::~GuestFirmware() {
  if (!poll() && bus_.failure().empty()) stop(std::chrono::milliseconds(2000));
}

std::optional<int> GuestFirmware::poll() {
  bus_.pump(0);
  return bus_.firmware_exit_status();
}

void GuestFirmware::request_stop() {
  if (!poll()) bus_.signal_firmware(SIGTERM);
}

int GuestFirmware::stop(std::chrono::milliseconds grace) {
  if (const std::optional<int> status = poll()) return *status;
  request_stop();
  const auto give_up = std::chrono::steady_clock::now() + grace;
  while (!poll() && bus_.failure().empty() && std::chrono::steady_clock::now() < give_up) {
    bus_.pump(5);
  }
  if (!poll() && bus_.failure().empty()) {
    bus_.signal_firmware(SIGKILL);
    const auto killed_by = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!poll() && bus_.failure().empty() && std::chrono::steady_clock::now() < killed_by) {
      bus_.pump(5);
    }
  }
  return bus_.firmware_exit_status().value_or(-1);
}

}  // namespace ep::hil
