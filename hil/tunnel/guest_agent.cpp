// ep-hil-guest: the tunnel's agent in the VM (docs/hil.md, "The tunnel"). Relays every CAN
// frame between its virtio-serial port and the guest's vcan, both ways and in order; starts
// the firmware when the harness says, signals it, reports its exit; reads its telemetry on the
// guest's DDS and forwards each sample. It exits when the harness says quit or goes away.
//
//   ep-hil-guest [--port DEVICE]   (default: the virtio-serial port named ep.can)
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <poll.h>
#include <sched.h>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "hil/harness/firmware_process.h"
#include "hil/tunnel/tunnel_link.h"
#include "hil/tunnel/tunnel_protocol.h"
#include "host/common/input_error.h"
#include "shared/can/can_socket.h"
#ifdef EP_HAVE_DDS
#include "hil/tunnel/tunnel_telemetry.h"
#include "host/telemetry/telemetry_subscriber.h"
#endif

namespace {

using namespace ep::hil::tunnel;

constexpr const char* kPortName = "ep.can";

// The device of the virtio-serial port named `name` (no udev in the guest: the kernel's
// /sys/class/virtio-ports/*/name says which /dev/vportNpM it is).
std::optional<std::string> find_port(const std::string& name) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/sys/class/virtio-ports", error)) {
    std::ifstream file(entry.path() / "name");
    std::string text;
    if (std::getline(file, text) && text == name) {
      return "/dev/" + entry.path().filename().string();
    }
  }
  return std::nullopt;
}

class Agent {
 public:
  explicit Agent(int port_fd) : link_(port_fd) {}

  int run() {
    if (!wait_for_host()) return say_failed("the harness did not connect within 300 s");
    if (!link_.send({MessageType::ready, ""})) return say_failed("cannot reach the host");
    for (;;) {
      pollfd descriptors[2] = {{link_.fd(), POLLIN, 0}, {bus_.fd(), POLLIN, 0}};
      const nfds_t count = bus_.fd() >= 0 ? 2 : 1;
      ::poll(descriptors, count, busy() ? 2 : 100);
      std::vector<Message> messages;
      const bool alive = link_.receive(messages, 0);
      for (const Message& message : messages) {
        if (!handle(message)) return finish();
      }
      if (!alive) return finish();  // the harness went away
      relay_bus_frames();
      report_exit();
      forward_telemetry();
    }
  }

 private:
  bool busy() const { return firmware_ && !exit_reported_; }

  // A virtio-serial port hangs up (POLLHUP) until the host end is connected.
  bool wait_for_host() {
    for (int attempt = 0; attempt < 15000; ++attempt) {
      pollfd descriptor{link_.fd(), POLLOUT, 0};
      ::poll(&descriptor, 1, 100);
      if ((descriptor.revents & POLLOUT) && !(descriptor.revents & POLLHUP)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  int say_failed(const std::string& why) {
    std::fprintf(stderr, "ep-hil-guest: %s\n", why.c_str());
    return 1;
  }

  int finish() {
    if (firmware_ && !firmware_->poll()) firmware_->stop(std::chrono::milliseconds(2000));
    return 0;
  }

  void fail(const std::string& why) {
    link_.send({MessageType::failure, why});
    std::fprintf(stderr, "ep-hil-guest: %s\n", why.c_str());
  }

  // False when the agent is done.
  bool handle(const Message& message) {
    switch (message.type) {
      case MessageType::frame: {
        const std::optional<WireFrame> wire = read_frame(message.payload);
        if (!wire || bus_.fd() < 0) {
          fail(wire ? "a frame before the bus was opened" : "a malformed frame");
          return false;
        }
        ep::can::Frame frame;
        frame.id = wire->can_id;
        frame.size = wire->size;
        frame.data = wire->data;
        if (!bus_.send(frame)) ++send_failures_;
        return true;
      }
      case MessageType::start:
        return start(read_strings(message.payload));
      case MessageType::signal:
        if (firmware_ && !firmware_->poll()) {
          if (std::stoi(message.payload) == SIGKILL) {
            firmware_->stop(std::chrono::milliseconds(0));
          } else {
            firmware_->request_stop();
          }
        }
        return true;
      case MessageType::quit:
        return false;
      default:
        fail("a guest's message from the host");
        return false;
    }
  }

  // strings: interface, DDS domain, log path, program, arguments.
  bool start(const std::vector<std::string>& strings) {
    if (strings.size() < 4) {
      fail("a start without interface, domain, log and program");
      return false;
    }
    if (firmware_ && !firmware_->poll()) firmware_->stop(std::chrono::milliseconds(2000));
    if (bus_.fd() < 0 || bus_.interface() != strings[0]) {
      ep::can::SocketOptions options;
      options.receive_buffer_bytes = 8 << 20;
      std::string error;
      if (!bus_.open(strings[0], options, error)) {
        fail(error);
        return false;
      }
    }
#ifdef EP_HAVE_DDS
    subscriber_.reset();
    matched_ = -1;
    if (const int domain = std::stoi(strings[1]); domain >= 0) {
      ep::telemetry::SubscriberOptions options;
      options.domain = domain;
      subscriber_ = std::make_unique<ep::telemetry::TelemetrySubscriber>(options);
    }
#endif
    exit_reported_ = false;
    try {
      firmware_ = std::make_unique<ep::hil::FirmwareProcess>(
          strings[3], std::vector<std::string>(strings.begin() + 4, strings.end()), strings[2]);
    } catch (const ep::InputError& error) {
      fail(error.what());
      return false;
    }
    return true;
  }

  void relay_bus_frames() {
    if (bus_.fd() < 0) return;
    ep::can::Frame frame;
    bool yielded = false;
    for (;;) {
      if (bus_.receive(frame) != ep::can::ReceiveStatus::frame) {
        // A node sends its frames in a burst: let it finish (one vCPU), then send them at once.
        if (yielded) break;
        sched_yield();
        yielded = true;
        continue;
      }
      WireFrame wire;
      wire.can_id = frame.id;
      wire.size = frame.size;
      wire.data = frame.data;
      link_.queue(frame_message(wire));
    }
    link_.flush();
  }

  void report_exit() {
    if (!firmware_ || exit_reported_) return;
    if (const std::optional<int> status = firmware_->poll()) {
      relay_bus_frames();  // its last frames before its exit
      link_.send({MessageType::exited, std::to_string(*status)});
      exit_reported_ = true;
    }
  }

  void forward_telemetry() {
#ifdef EP_HAVE_DDS
    if (!subscriber_) return;
    while (std::optional<ep::telemetry::TelemetryRecord> record =
               subscriber_->next(std::chrono::milliseconds(0))) {
      link_.send({MessageType::telemetry, telemetry_json(*record)});
    }
    const int matched = subscriber_->matched_writers();
    if (matched != matched_) {
      matched_ = matched;
      link_.send({MessageType::matched, std::to_string(matched)});
    }
#endif
  }

  TunnelLink link_;
  ep::can::CanSocket bus_;
  std::unique_ptr<ep::hil::FirmwareProcess> firmware_;
  bool exit_reported_ = false;
  std::uint64_t send_failures_ = 0;
#ifdef EP_HAVE_DDS
  std::unique_ptr<ep::telemetry::TelemetrySubscriber> subscriber_;
  int matched_ = -1;
#endif
};

}  // namespace

int main(int argc, char** argv) {
  std::optional<std::string> port;
  for (int index = 1; index < argc; ++index) {
    const std::string argument = argv[index];
    if (argument == "--port" && index + 1 < argc) {
      port = argv[++index];
    } else {
      std::fprintf(stderr, "usage: ep-hil-guest [--port DEVICE]\n");
      return 2;
    }
  }
  if (!port) port = find_port(kPortName);
  if (!port) {
    std::fprintf(stderr,
                 "ep-hil-guest: no virtio-serial port named %s (is virtio_console loaded, and "
                 "did qemu get -device virtserialport,name=%s?)\n",
                 kPortName, kPortName);
    return 2;
  }
  const int fd = ::open(port->c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    std::perror(("ep-hil-guest: " + *port).c_str());
    return 2;
  }
  return Agent(fd).run();
}
