// The host's side of the tunnel to a VM (docs/hil.md, "The tunnel"): the HIL's bus when the
// firmware runs in a guest whose vcan the agent (hil/tunnel/guest_agent.cpp) relays. Each port
// (the plant, the second node) hears, as on a real bus, every other node's frames its filters
// select: the firmware's from the guest, and the other local ports' at once. The same link
// carries the control of the firmware in the guest and its telemetry from the guest's reader.
// A link that fails ends every port's receiving with an error that names it.
#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hil/bus/bus_port.h"
#include "hil/tunnel/tunnel_link.h"

namespace ep::hil::tunnel {

class TunnelPort;

class TunnelBus final : public Bus {
 public:
  // Connects to the agent at `socket_path`: the file of the memory qemu's ivshmem device shares
  // with the guest, or the Unix socket of its virtio-serial port's chardev; then waits until
  // the agent says it is ready, up to `timeout_s` (the VM's boot). `interface`: the vcan the
  // firmware uses in the guest. Throws InputError naming what failed.
  TunnelBus(const std::filesystem::path& socket_path, std::string interface, double timeout_s);
  ~TunnelBus() override;

  std::unique_ptr<BusPort> open_port(const can::SocketOptions& options) override;
  const std::string& interface() const override { return interface_; }

  // The firmware in the guest: started with `program` and `arguments`, its output into
  // `log_path` (a path both sides see), a telemetry reader on `dds_domain` (-1: none).
  bool start_firmware(const std::string& program, const std::vector<std::string>& arguments,
                      const std::filesystem::path& log_path, int dds_domain);
  bool signal_firmware(int signal);
  // Its exit status once the agent reported it; cleared by the next start.
  std::optional<int> firmware_exit_status() const { return exit_status_; }
  // The guest reader's matched telemetry writers, and its samples (JSON) in arrival order.
  int matched_writers() const { return matched_writers_; }
  std::optional<std::string> next_telemetry(int timeout_ms);

  // Takes what the link carries within `timeout_ms` and hands it out: frames to the ports,
  // the rest to the state above. False once the link failed.
  bool pump(int timeout_ms);
  // Why the tunnel failed: "" while it works.
  const std::string& failure() const { return failure_; }

  // Puts `frame` from `sender` on the bus: to the other local ports, and to the guest.
  bool send_from(const TunnelPort& sender, const can::Frame& frame);
  void add(TunnelPort* port) { ports_.push_back(port); }
  void remove(TunnelPort* port);

 private:
  void fail(const std::string& why);

  void* memory_ = nullptr;  // the shared memory, when the tunnel is one
  std::unique_ptr<TunnelLink> link_;
  std::string interface_;
  std::vector<TunnelPort*> ports_;
  std::optional<int> exit_status_;
  int matched_writers_ = 0;
  std::deque<std::string> telemetry_;
  std::string failure_;
};

class TunnelPort final : public BusPort {
 public:
  TunnelPort(TunnelBus& bus, const can::SocketOptions& options);
  ~TunnelPort() override { bus_.remove(this); }
  bool send(const can::Frame& frame) override { return bus_.send_from(*this, frame); }
  can::ReceiveStatus receive(can::Frame& frame) override;
  bool wait_readable(int timeout_ms) override;
  std::string failure() const override { return bus_.failure(); }

  // Whether this port's filters take `id`; queues it if so.
  void offer(const can::Frame& frame);

 private:
  TunnelBus& bus_;
  std::vector<can::IdFilter> filters_;
  bool receive_nothing_;
  std::deque<can::Frame> frames_;
};

}  // namespace ep::hil::tunnel
