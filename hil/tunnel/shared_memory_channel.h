// The tunnel's stream on memory the host and the guest share: qemu's ivshmem-plain device,
// whose memory is a file on the host (hil/vm/run --shared-memory FILE) and the device's BAR 2 in
// the guest. Two single-producer rings, one each way, with byte counts as indices; each side
// polls, so a frame crosses in microseconds where a TCG guest's virtio-serial port takes a VM
// exit and an interrupt. Each side says it is there and when it leaves; the guest also beats a
// heartbeat, so a VM that dies is told apart from one that is quiet.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hil/tunnel/byte_channel.h"

namespace ep::hil::tunnel {

inline constexpr std::size_t kSharedMemoryBytes = 1 << 20;  // the device's size: a power of 2

enum class Side { host, guest };

class SharedMemoryChannel final : public ByteChannel {
 public:
  // `memory`: kSharedMemoryBytes mapped (and kept mapped by the caller) on `side`.
  SharedMemoryChannel(void* memory, Side side);
  ~SharedMemoryChannel() override;

  long read_some(char* buffer, std::size_t size) override;
  bool write_all(std::string_view bytes) override;
  void wait_readable(int timeout_ms) override;
  int poll_fd() const override { return -1; }
  const std::string& error() const override { return error_; }

  // The guest's side: one beat per pass of its loop.
  void beat();
  // Whether the other side has said it is there.
  bool peer_present() const;

 private:
  bool peer_gone();

  unsigned char* memory_;
  Side side_;
  std::string error_;
  bool peer_seen_ = false;
  std::uint64_t last_beat_ = 0;
  std::int64_t last_beat_change_ns_ = 0;
};

// Maps the file `path` (the host's side of the device) or the guest's ivshmem BAR, read-write,
// kSharedMemoryBytes; nullptr with `error` saying why. unmap_shared_memory undoes it.
void* map_shared_memory_file(const std::string& path, std::string& error);
void unmap_shared_memory(void* memory);
// The guest's ivshmem-plain device's BAR 2 ("/sys/bus/pci/devices/X/resource2"), or "" when
// the VM has none.
std::string find_ivshmem_bar();

}  // namespace ep::hil::tunnel
