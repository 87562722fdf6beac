#include "host/cli/stop_signal.h"

#include <csignal>

namespace {

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) { stop_requested = true; }

}  // namespace

namespace ep::cli {

const std::atomic<bool>& install_stop_handlers() {
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  return stop_requested;
}

}  // namespace ep::cli
