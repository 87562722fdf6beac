#include "host/common/candump_log.h"

#include <cstdio>

namespace ep {

CandumpLog::CandumpLog(const std::filesystem::path& path, std::string interface)
    : file_(path), interface_(std::move(interface)) {}

void CandumpLog::frame(double time_s, std::uint32_t id, std::span<const std::uint8_t> data) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.6f) %s %03X#", time_s, interface_.c_str(), unsigned(id));
  buffer_ += text;
  for (const std::uint8_t byte : data) {
    std::snprintf(text, sizeof text, "%02X", unsigned(byte));
    buffer_ += text;
  }
  buffer_ += '\n';
  ++frames_;
  if (buffer_.size() > (1u << 16)) {
    file_.append(buffer_);
    buffer_.clear();
  }
}

void CandumpLog::finish() {
  file_.append(buffer_);
  buffer_.clear();
  file_.commit();
}

}  // namespace ep
