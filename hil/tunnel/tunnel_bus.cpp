#include "hil/tunnel/tunnel_bus.h"

#include <algorithm>
#include <chrono>
#include <linux/can.h>

#include "hil/tunnel/fd_channel.h"
#include "hil/tunnel/shared_memory_channel.h"
#include "host/common/input_error.h"

namespace ep::hil::tunnel {
namespace {

int parse_int(const std::string& text) {
  try {
    return std::stoi(text);
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

TunnelBus::TunnelBus(const std::filesystem::path& socket_path, std::string interface,
                     double timeout_s)
    : interface_(std::move(interface)) {
  std::string error;
  std::error_code status_error;
  if (std::filesystem::is_regular_file(socket_path, status_error)) {
    // The memory qemu's ivshmem device shares with the guest.
    memory_ = map_shared_memory_file(socket_path.string(), error);
    if (!memory_) throw InputError("the tunnel to the VM: " + error);
    link_ =
        std::make_unique<TunnelLink>(std::make_unique<SharedMemoryChannel>(memory_, Side::host));
  } else {
    const int fd = connect_unix_socket(socket_path.string(), timeout_s, error);
    if (fd < 0) throw InputError("the tunnel to the VM: " + error);
    link_ = std::make_unique<TunnelLink>(std::make_unique<FdChannel>(fd));
  }
  // The agent says it is ready once the guest has booted and its bus is open.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool ready = false;
  while (!ready && std::chrono::steady_clock::now() < give_up) {
    std::vector<Message> messages;
    const bool alive = link_->receive(messages, 100);
    for (const Message& message : messages) {
      if (message.type == MessageType::ready) ready = true;
      if (message.type == MessageType::failure) {
        throw InputError("the VM's agent failed: " + message.payload);
      }
    }
    if (!alive && !ready) throw InputError("the tunnel to the VM " + link_->failure());
  }
  if (!ready) {
    throw InputError("the VM's agent did not answer within " + std::to_string(int(timeout_s)) +
                     " s on '" + socket_path.string() + "'");
  }
}

TunnelBus::~TunnelBus() {
  if (link_ && !link_->failed()) link_->send({MessageType::quit, ""});
  link_.reset();
  unmap_shared_memory(memory_);
}

std::unique_ptr<BusPort> TunnelBus::open_port(const can::SocketOptions& options) {
  if (!failure_.empty()) throw InputError("the tunnel to the VM failed: " + failure_);
  return std::make_unique<TunnelPort>(*this, options);
}

void TunnelBus::remove(TunnelPort* port) {
  ports_.erase(std::remove(ports_.begin(), ports_.end(), port), ports_.end());
}

void TunnelBus::fail(const std::string& why) {
  if (failure_.empty()) failure_ = why;
}

bool TunnelBus::send_from(const TunnelPort& sender, const can::Frame& frame) {
  if (!failure_.empty()) return false;
  for (TunnelPort* port : ports_) {
    if (port != &sender) port->offer(frame);
  }
  WireFrame wire;
  wire.can_id = frame.id & CAN_SFF_MASK;
  wire.size = frame.size;
  wire.data = frame.data;
  // Sent with the next pump: the plant's replies and SYNC of a tick go in one write.
  link_->queue(frame_message(wire));
  return true;
}

bool TunnelBus::pump(int timeout_ms) {
  if (!failure_.empty()) return false;
  if (!link_->flush()) {
    fail("the tunnel to the VM " + link_->failure());
    return false;
  }
  std::vector<Message> messages;
  const bool alive = link_->receive(messages, timeout_ms);
  for (const Message& message : messages) {
    switch (message.type) {
      case MessageType::frame: {
        const std::optional<WireFrame> wire = read_frame(message.payload);
        if (!wire) {
          fail("the VM's agent sent a frame of " + std::to_string(message.payload.size()) +
               " bytes");
          break;
        }
        // As a raw socket reads it: classic data frames only, standard ids.
        if (wire->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) break;
        can::Frame frame;
        frame.id = wire->can_id & CAN_SFF_MASK;
        frame.size = wire->size;
        frame.data = wire->data;
        for (TunnelPort* port : ports_) port->offer(frame);
        break;
      }
      case MessageType::exited:
        exit_status_ = parse_int(message.payload);
        break;
      case MessageType::matched:
        matched_writers_ = parse_int(message.payload);
        break;
      case MessageType::telemetry:
        telemetry_.push_back(message.payload);
        break;
      case MessageType::failure:
        fail("the VM's agent failed: " + message.payload);
        break;
      default:
        fail("the VM's agent sent a host's message");
        break;
    }
  }
  if (!alive) fail("the tunnel to the VM " + link_->failure() + " (the VM's agent stopped?)");
  return failure_.empty();
}

bool TunnelBus::start_firmware(const std::string& program,
                               const std::vector<std::string>& arguments,
                               const std::filesystem::path& log_path, int dds_domain) {
  exit_status_.reset();
  matched_writers_ = 0;
  telemetry_.clear();
  std::vector<std::string> strings = {interface_, std::to_string(dds_domain), log_path.string(),
                                      program};
  strings.insert(strings.end(), arguments.begin(), arguments.end());
  link_->queue({MessageType::start, strings_payload(strings)});
  if (!link_->flush()) {
    fail("the tunnel to the VM " + link_->failure());
    return false;
  }
  return true;
}

bool TunnelBus::signal_firmware(int signal) {
  if (!failure_.empty()) return false;
  link_->queue({MessageType::signal, std::to_string(signal)});
  if (!link_->flush()) {
    fail("the tunnel to the VM " + link_->failure());
    return false;
  }
  return true;
}

std::optional<std::string> TunnelBus::next_telemetry(int timeout_ms) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (telemetry_.empty() && failure_.empty()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pump(int(std::min<long long>(left.count(), 50)));
  }
  if (telemetry_.empty()) return std::nullopt;
  std::string sample = std::move(telemetry_.front());
  telemetry_.pop_front();
  return sample;
}

TunnelPort::TunnelPort(TunnelBus& bus, const can::SocketOptions& options)
    : bus_(bus),
      filters_(options.filters.begin(), options.filters.end()),
      receive_nothing_(options.receive_nothing) {
  bus_.add(this);
}

void TunnelPort::offer(const can::Frame& frame) {
  if (receive_nothing_) return;
  const bool wanted = filters_.empty() ||
                      std::any_of(filters_.begin(), filters_.end(), [&](const can::IdFilter& f) {
                        return (frame.id & f.mask) == (f.id & f.mask);
                      });
  if (wanted) frames_.push_back(frame);
}

can::ReceiveStatus TunnelPort::receive(can::Frame& frame) {
  if (frames_.empty()) bus_.pump(0);
  if (!frames_.empty()) {
    frame = frames_.front();
    frames_.pop_front();
    return can::ReceiveStatus::frame;
  }
  return bus_.failure().empty() ? can::ReceiveStatus::none : can::ReceiveStatus::error;
}

bool TunnelPort::wait_readable(int timeout_ms) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (frames_.empty() && bus_.failure().empty()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    bus_.pump(int(left.count()));
  }
  return !frames_.empty();
}

}  // namespace ep::hil::tunnel
