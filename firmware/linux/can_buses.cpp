#include "firmware/linux/can_buses.h"

#include "firmware/linux/firmware_error.h"

namespace ep::firmware {
namespace {

constexpr int kReceiveBufferBytes = 1 << 20;

}  // namespace

CanBuses::CanBuses(const std::vector<std::string>& interfaces,
                   std::span<const can::IdFilter> filters) {
  can::SocketOptions options;
  options.filters = filters;
  options.receive_own = true;
  options.receive_buffer_bytes = kReceiveBufferBytes;
  for (const std::string& interface : interfaces) {
    can::CanSocket socket;
    std::string error;
    if (!socket.open(interface, options, error)) throw FirmwareError(error);
    poll_set_.push_back({socket.fd(), POLLIN, 0});
    sockets_.push_back(std::move(socket));
  }
}

bool CanBuses::send(int bus, const can::Frame& frame) {
  if (bus < 0 || std::size_t(bus) >= sockets_.size()) return false;
  return sockets_[std::size_t(bus)].send(frame);
}

bool CanBuses::receive(can::Frame& frame) {
  for (std::size_t offset = 0; offset < sockets_.size(); ++offset) {
    const std::size_t index = (next_ + offset) % sockets_.size();
    if (sockets_[index].receive(frame) == can::ReceiveStatus::frame) {
      next_ = (index + 1) % sockets_.size();
      return true;
    }
  }
  return false;
}

void CanBuses::wait_readable(std::int64_t timeout_ns) {
  const int timeout_ms = int((timeout_ns + 999999) / 1000000);
  ::poll(poll_set_.data(), nfds_t(poll_set_.size()), timeout_ms);
}

}  // namespace ep::firmware
