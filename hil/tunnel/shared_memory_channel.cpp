#include "hil/tunnel/shared_memory_channel.h"

#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sys/mman.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace ep::hil::tunnel {
namespace {

// Layout: the control block (one cache line per index), then the ring to the guest, then the
// ring to the host.
constexpr std::size_t kControlBytes = 4096;
constexpr std::size_t kRingBytes = (kSharedMemoryBytes - kControlBytes) / 2 & ~std::size_t(4095);
// A guest that has not beaten for this long is gone (a TCG guest under load still beats every
// few milliseconds).
constexpr std::int64_t kHeartbeatTimeoutNs = 5'000'000'000;

enum Presence : std::uint64_t { absent = 0, present = 1, left = 2 };

struct alignas(64) Index {
  std::atomic<std::uint64_t> value;
};

struct Control {
  Index to_guest_written, to_guest_read, to_host_written, to_host_read;
  Index host_presence, guest_presence, guest_heartbeat;
};
static_assert(sizeof(Control) <= kControlBytes);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Control& control_of(unsigned char* memory) { return *reinterpret_cast<Control*>(memory); }

}  // namespace

SharedMemoryChannel::SharedMemoryChannel(void* memory, Side side)
    : memory_(static_cast<unsigned char*>(memory)), side_(side) {
  Control& control = control_of(memory_);
  (side_ == Side::host ? control.host_presence : control.guest_presence)
      .value.store(present, std::memory_order_release);
  last_beat_change_ns_ = monotonic_ns();
}

SharedMemoryChannel::~SharedMemoryChannel() {
  Control& control = control_of(memory_);
  (side_ == Side::host ? control.host_presence : control.guest_presence)
      .value.store(left, std::memory_order_release);
}

bool SharedMemoryChannel::peer_present() const {
  const Control& control = control_of(memory_);
  return (side_ == Side::host ? control.guest_presence : control.host_presence)
             .value.load(std::memory_order_acquire) == present;
}

bool SharedMemoryChannel::peer_gone() {
  Control& control = control_of(memory_);
  const std::uint64_t peer = (side_ == Side::host ? control.guest_presence : control.host_presence)
                                 .value.load(std::memory_order_acquire);
  if (peer == left) {
    error_ = "closed by the other end";
    return true;
  }
  if (side_ == Side::host && peer == present) {
    const std::uint64_t beat = control.guest_heartbeat.value.load(std::memory_order_acquire);
    const std::int64_t now = monotonic_ns();
    if (!peer_seen_) {
      // The silence counts from the guest's arrival, not from the host's (the VM's boot).
      peer_seen_ = true;
      last_beat_ = beat;
      last_beat_change_ns_ = now;
    } else if (beat != last_beat_) {
      last_beat_ = beat;
      last_beat_change_ns_ = now;
    } else if (now - last_beat_change_ns_ > kHeartbeatTimeoutNs) {
      error_ = "silent: the VM's agent stopped answering (no heartbeat for 5 s)";
      return true;
    }
  }
  return false;
}

void SharedMemoryChannel::beat() {
  // The guest alone writes it: a load and a store, no read-modify-write (which a TCG guest
  // runs exclusively on device memory, slowly).
  Index& heartbeat = control_of(memory_).guest_heartbeat;
  heartbeat.value.store(heartbeat.value.load(std::memory_order_relaxed) + 1,
                        std::memory_order_release);
}

long SharedMemoryChannel::read_some(char* buffer, std::size_t size) {
  if (!error_.empty()) return -1;
  Control& control = control_of(memory_);
  const bool host = side_ == Side::host;
  unsigned char* data = memory_ + kControlBytes + (host ? kRingBytes : 0);
  Index& written = host ? control.to_host_written : control.to_guest_written;
  Index& read = host ? control.to_host_read : control.to_guest_read;
  const std::uint64_t end = written.value.load(std::memory_order_acquire);
  const std::uint64_t start = read.value.load(std::memory_order_relaxed);
  if (end == start) return peer_gone() ? -1 : 0;
  std::size_t count = std::size_t(end - start) < size ? std::size_t(end - start) : size;
  for (std::size_t index = 0; index < count; ++index) {
    buffer[index] = char(data[(start + index) % kRingBytes]);
  }
  read.value.store(start + count, std::memory_order_release);
  return long(count);
}

bool SharedMemoryChannel::write_all(std::string_view bytes) {
  if (!error_.empty()) return false;
  Control& control = control_of(memory_);
  const bool host = side_ == Side::host;
  unsigned char* data = memory_ + kControlBytes + (host ? 0 : kRingBytes);
  Index& written = host ? control.to_guest_written : control.to_host_written;
  Index& read = host ? control.to_guest_read : control.to_host_read;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::uint64_t end = written.value.load(std::memory_order_relaxed);
    const std::uint64_t free_bytes =
        kRingBytes - (end - read.value.load(std::memory_order_acquire));
    if (free_bytes == 0) {
      if (peer_gone()) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      continue;
    }
    const std::size_t count = std::size_t(free_bytes) < bytes.size() - done
                                  ? std::size_t(free_bytes)
                                  : bytes.size() - done;
    for (std::size_t index = 0; index < count; ++index) {
      data[(end + index) % kRingBytes] = static_cast<unsigned char>(bytes[done + index]);
    }
    written.value.store(end + count, std::memory_order_release);
    done += count;
  }
  return true;
}

void SharedMemoryChannel::wait_readable(int timeout_ms) {
  Control& control = control_of(memory_);
  const bool host = side_ == Side::host;
  Index& written = host ? control.to_host_written : control.to_guest_written;
  Index& read = host ? control.to_host_read : control.to_guest_read;
  const std::int64_t start = monotonic_ns();
  const std::int64_t give_up = start + std::int64_t(timeout_ms) * 1'000'000;
  // Spin a little (a reply is usually on its way), then sleep in short steps.
  for (;;) {
    if (written.value.load(std::memory_order_acquire) !=
        read.value.load(std::memory_order_relaxed)) {
      return;
    }
    const std::int64_t now = monotonic_ns();
    if (now >= give_up || peer_gone()) return;
    if (now - start > 50'000) std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
}

void* map_shared_memory_file(const std::string& path, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open '" + path + "': " + std::strerror(errno);
    return nullptr;
  }
  struct stat status {};
  if (::fstat(fd, &status) != 0 || std::size_t(status.st_size) < kSharedMemoryBytes) {
    error =
        "'" + path + "' is not " + std::to_string(kSharedMemoryBytes) + " bytes of shared memory";
    ::close(fd);
    return nullptr;
  }
  void* memory = ::mmap(nullptr, kSharedMemoryBytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (memory == MAP_FAILED) {
    error = "cannot map '" + path + "': " + std::strerror(errno);
    return nullptr;
  }
  return memory;
}

void unmap_shared_memory(void* memory) {
  if (memory) ::munmap(memory, kSharedMemoryBytes);
}

std::string find_ivshmem_bar() {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/sys/bus/pci/devices", error)) {
    std::ifstream vendor(entry.path() / "vendor"), device(entry.path() / "device");
    std::string vendor_id, device_id;
    vendor >> vendor_id;
    device >> device_id;
    // Red Hat's virtio vendor id, ivshmem's device id.
    if (vendor_id == "0x1af4" && device_id == "0x1110") {
      std::ofstream(entry.path() / "enable") << "1";
      return (entry.path() / "resource2").string();
    }
  }
  return "";
}

}  // namespace ep::hil::tunnel
