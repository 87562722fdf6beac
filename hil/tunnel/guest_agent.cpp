// ep-hil-guest: the tunnel's agent in the VM (docs/hil.md, "The tunnel"). Relays every CAN
// frame between the tunnel and the guest's vcan, both ways and in order; starts the firmware
// when the harness says, signals it, reports its exit; reads its telemetry on the guest's DDS
// and forwards each sample. It exits when the harness says quit or goes away. The tunnel: the
// VM's ivshmem device when it has one (hil/vm/run --shared-memory), else its virtio-serial port
// named ep.can (hil/vm/run --port).
//
//   ep-hil-guest [--port DEVICE]
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <poll.h>
#include <pthread.h>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "hil/harness/firmware_process.h"
#include "hil/tunnel/fd_channel.h"
#include "hil/tunnel/shared_memory_channel.h"
#include "hil/tunnel/tunnel_link.h"
#include "hil/tunnel/tunnel_protocol.h"
#include "host/common/input_error.h"
#include "shared/can/can_socket.h"
#include "shared/motor/actuator_description.h"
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

// Above ep-firmware's SCHED_FIFO priority (firmware/linux/realtime.h: 80 by default) while the
// plant's frames of a tick go onto the vcan; below it, but above everything else in the guest
// (the DDS threads), while the firmware runs: the relay is the bus, and a bus does not wait.
constexpr int kBurstPriority = 90;
constexpr int kRelayPriority = 70;
// How far the firmware's telemetry may lag the plant's SYNCs, in ticks: a quarter of its queue.
constexpr std::uint64_t kTelemetryLagTicks = 64;
// How long a SYNC may wait for it: half the firmware's default sync timeout (1 s). Longer, and
// the firmware would force a tick and go SAFE sync_lost for a pause of the harness's own; a
// queue that overflows instead shows in the telemetry check as the samples it lost.
constexpr std::chrono::milliseconds kLongestSyncHold{500};

// SCHED_FIFO at `priority`, or the normal scheduler for 0; nothing when not allowed.
void set_priority(int priority) {
  sched_param parameters{};
  parameters.sched_priority = priority;
  pthread_setschedparam(pthread_self(), priority > 0 ? SCHED_FIFO : SCHED_OTHER, &parameters);
}

class Agent {
 public:
  // `shared`: the channel when it is the shared memory (it polls; the agent beats for it).
  Agent(std::unique_ptr<ByteChannel> channel, SharedMemoryChannel* shared)
      : link_(std::move(channel)), shared_(shared) {}

  int run() {
    if (!shared_ && !wait_for_host()) {
      return say_failed("the harness did not connect within 300 s");
    }
    if (!link_.send({MessageType::ready, ""})) return say_failed("cannot reach the host");
    for (;;) {
      if (shared_) shared_->beat();
      wait();
      std::vector<Message> messages;
      const bool alive = link_.receive(messages, 0);
      held_.insert(held_.end(), std::make_move_iterator(messages.begin()),
                   std::make_move_iterator(messages.end()));
      if (!put_on_bus()) return finish();
      if (!alive) return finish();  // the harness went away
      relay_bus_frames();
      report_exit();
      forward_telemetry();
      link_.flush();
    }
  }

  // Hands out the harness's messages in order. The plant's frames of a tick go onto the vcan
  // as one burst, as the plant on a vcan of its own would put them: above the firmware's
  // SCHED_FIFO priority meanwhile, or each frame would wake the firmware and the agent wait for
  // it (in a one-CPU TCG guest, 0.17 ms a frame). A SYNC waits while the firmware's telemetry is
  // more than kTelemetryLagTicks behind: a TCG guest's DDS publishes slower than the plant can
  // tick, and the firmware's queue (256 samples) would overflow; but not for longer than
  // kLongestSyncHold. False when the agent is done.
  bool put_on_bus() {
    bool raised = false;
    while (!held_.empty()) {
      const Message& message = held_.front();
      if (message.type == MessageType::frame) {
        const std::optional<WireFrame> wire = read_frame(message.payload);
        const bool sync = wire && wire->can_id == ep::motor::kSyncCanId;
        if (sync && telemetry_behind() && !hold_over()) break;
        if (sync) sync_held_since_.reset();
        if (!raised) set_priority(kBurstPriority);
        raised = true;
      }
      if (!handle(message)) return false;
      held_.pop_front();
    }
    // While the firmware runs the relay stays above the guest's other threads (not above the
    // firmware), except while it waits for the telemetry: then they must run.
    if (raised || telemetry_behind()) {
      set_priority(busy() && !telemetry_behind() ? kRelayPriority : 0);
    }
    return true;
  }

  // Whether the SYNC at the front has waited kLongestSyncHold; its wait starts now if not yet.
  bool hold_over() {
    const auto now = std::chrono::steady_clock::now();
    if (!sync_held_since_) sync_held_since_ = now;
    return now - *sync_held_since_ >= kLongestSyncHold;
  }

  bool telemetry_behind() const {
#ifdef EP_HAVE_DDS
    return subscriber_ && busy() && syncs_ > samples_ + kTelemetryLagTicks;
#else
    return false;
#endif
  }

 private:
  bool busy() const { return firmware_ && !exit_reported_; }

  // Until the bus or the tunnel has something. The shared memory has no descriptor: while the
  // firmware runs, look at it every 50 us (a TCG guest wakes about 0.17 ms late); before the
  // plant's first SYNC every 5 ms, which leaves the guest's one CPU to the firmware's start and
  // its DDS discovery (the firmware forces a tick after 1 s without SYNC).
  void wait() {
    pollfd descriptors[2] = {{bus_.fd(), POLLIN, 0}, {link_.channel().poll_fd(), POLLIN, 0}};
    const nfds_t count = descriptors[1].fd >= 0 ? 2 : 1;
    timespec timeout{};
    if (shared_) {
      timeout.tv_nsec = busy() && syncs_ > 0 ? 50'000 : 5'000'000;
    } else {
      timeout.tv_nsec = busy() ? 2'000'000 : 100'000'000;
    }
    ::ppoll(descriptors, count, &timeout, nullptr);
  }

  // A virtio-serial port hangs up (POLLHUP) until the host end is connected.
  bool wait_for_host() {
    for (int attempt = 0; attempt < 15000; ++attempt) {
      pollfd descriptor{link_.channel().poll_fd(), POLLOUT, 0};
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
        bus_.send(frame);
        if (frame.id == ep::motor::kSyncCanId) ++syncs_;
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
    // A reader per firmware run, as a reader on the bench would be: what it counts as matched
    // is this run's writer.
    subscriber_.reset();
    if (const int domain = std::stoi(strings[1]); domain >= 0) {
      ep::telemetry::SubscriberOptions options;
      options.domain = domain;
      subscriber_ = std::make_unique<ep::telemetry::TelemetrySubscriber>(options);
    }
    matched_ = -1;
#endif
    exit_reported_ = false;
    syncs_ = 0;
    samples_ = 0;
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
    // The firmware (above the agent's priority) has sent its tick's frames by the time the
    // agent runs: they cross in one write.
    ep::can::Frame frame;
    while (bus_.receive(frame) == ep::can::ReceiveStatus::frame) {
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
      set_priority(0);  // the DDS threads deliver the last samples now
    }
  }

  // Each sample as it arrives (counted, for the pace of the SYNCs); the reader's discovery
  // until it has found the firmware, and again once the firmware has exited.
  void forward_telemetry() {
#ifdef EP_HAVE_DDS
    if (!subscriber_) return;
    while (std::optional<ep::telemetry::TelemetryRecord> record =
               subscriber_->next(std::chrono::milliseconds(0))) {
      link_.queue({MessageType::telemetry, telemetry_json(*record)});
      ++samples_;
    }
    if (matched_ <= 0 || !busy()) {
      const int matched = subscriber_->matched_writers();
      if (matched != matched_) {
        matched_ = matched;
        link_.send({MessageType::matched, std::to_string(matched)});
      }
    }
#endif
  }

  TunnelLink link_;
  SharedMemoryChannel* shared_;
  ep::can::CanSocket bus_;
  std::unique_ptr<ep::hil::FirmwareProcess> firmware_;
  bool exit_reported_ = false;
  std::deque<Message> held_;   // the harness's messages not yet handed out
  std::optional<std::chrono::steady_clock::time_point> sync_held_since_;
  std::uint64_t syncs_ = 0;    // SYNCs put on the vcan since the firmware started
  std::uint64_t samples_ = 0;  // its telemetry samples read since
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
  if (!port) {
    if (const std::string bar = find_ivshmem_bar(); !bar.empty()) {
      std::string error;
      void* memory = map_shared_memory_file(bar, error);
      if (!memory) {
        std::fprintf(stderr, "ep-hil-guest: the ivshmem device: %s\n", error.c_str());
        return 2;
      }
      auto channel = std::make_unique<SharedMemoryChannel>(memory, Side::guest);
      SharedMemoryChannel* shared = channel.get();
      const int status = Agent(std::move(channel), shared).run();
      unmap_shared_memory(memory);
      return status;
    }
    port = find_port(kPortName);
  }
  if (!port) {
    std::fprintf(stderr,
                 "ep-hil-guest: the VM has no ivshmem device and no virtio-serial port named %s "
                 "(hil/vm/run --shared-memory FILE or --port %s=SOCKET)\n",
                 kPortName, kPortName);
    return 2;
  }
  const int fd = ::open(port->c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    std::perror(("ep-hil-guest: " + *port).c_str());
    return 2;
  }
  return Agent(std::make_unique<FdChannel>(fd), nullptr).run();
}
