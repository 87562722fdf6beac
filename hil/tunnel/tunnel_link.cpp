#include "hil/tunnel/tunnel_link.h"

namespace ep::hil::tunnel {

bool TunnelLink::send(const Message& message) {
  queue(message);
  return flush();
}

bool TunnelLink::flush() {
  if (failed()) return false;
  if (pending_.empty()) return true;
  const std::string bytes = std::move(pending_);
  pending_.clear();
  if (!channel_->write_all(bytes)) {
    failure_ = channel_->error();
    return false;
  }
  return true;
}

bool TunnelLink::receive(std::vector<Message>& messages, int timeout_ms) {
  if (failed()) return false;
  if (timeout_ms > 0) channel_->wait_readable(timeout_ms);
  char buffer[65536];
  for (;;) {
    const long count = channel_->read_some(buffer, sizeof buffer);
    if (count > 0) {
      reader_.append(std::string_view(buffer, std::size_t(count)));
      continue;
    }
    if (count < 0) failure_ = channel_->error();
    break;
  }
  Message message;
  std::string error;
  for (;;) {
    const MessageReader::Result result = reader_.next(message, error);
    if (result == MessageReader::Result::message) {
      messages.push_back(std::move(message));
    } else {
      if (result == MessageReader::Result::bad) failure_ = "a bad message: " + error;
      break;
    }
  }
  return !failed();
}

}  // namespace ep::hil::tunnel
