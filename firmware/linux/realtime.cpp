#include "firmware/linux/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace ep::firmware {

RealtimeReport enter_realtime(const RealtimeRequest& request) {
  RealtimeReport report;
  if (request.priority > 0) {
    sched_param parameters{};
    parameters.sched_priority = request.priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters);
    report.fifo = error == 0;
    report.text += report.fifo ? "SCHED_FIFO priority " + std::to_string(request.priority) + "\n"
                               : "no SCHED_FIFO (" + std::string(std::strerror(error)) +
                                     "; needs CAP_SYS_NICE or an rtprio limit): normal scheduling\n";
  }
  report.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  report.text += report.memory_locked
                     ? "memory locked\n"
                     : "memory not locked (" + std::string(std::strerror(errno)) +
                           "; needs CAP_IPC_LOCK or a memlock limit): page faults may add jitter\n";
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(request.cpu, &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    report.pinned = error == 0;
    report.text += report.pinned ? "pinned to CPU " + std::to_string(request.cpu) + "\n"
                                 : "not pinned to CPU " + std::to_string(request.cpu) + " (" +
                                       std::strerror(error) + ")\n";
  }
  return report;
}

}  // namespace ep::firmware
