// Ctrl-C and SIGTERM as a request to stop after the current generation: long commands
// (ep train, ep sweep) poll the flag and leave a resumable state behind.
#pragma once

#include <atomic>

namespace ep::cli {

// Installs the SIGINT and SIGTERM handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();

}  // namespace ep::cli
