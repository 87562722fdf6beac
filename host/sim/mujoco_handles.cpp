#include "host/sim/mujoco_handles.h"

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace ep {
namespace {

void ignore_warning(const char*) {}

[[noreturn]] void report_error_and_exit(const char* message) {
  std::fprintf(stderr, "ep: MuJoCo error: %s\n", message);
  std::exit(1);
}

}  // namespace

void install_mujoco_message_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = ignore_warning;
    mju_user_error = report_error_and_exit;
  });
}

}  // namespace ep
