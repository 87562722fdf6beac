#include "hil/harness/firmware_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "host/common/input_error.h"

namespace ep::hil {
namespace {

int exit_status(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 255;
}

}  // namespace

FirmwareProcess::FirmwareProcess(const std::filesystem::path& program,
                                 const std::vector<std::string>& arguments,
                                 const std::filesystem::path& log_path) {
  if (::access(program.c_str(), X_OK) != 0) {
    throw InputError("firmware '" + program.string() + "' is not an executable program (" +
                     std::strerror(errno) + "); give its path with --firmware");
  }
  std::vector<std::string> argv_storage;
  argv_storage.push_back(program.string());
  argv_storage.insert(argv_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : argv_storage) {
    command_line_ += (command_line_.empty() ? "" : " ") + argument;
    argv.push_back(argument.data());
  }
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const int result = posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (result != 0) {
    pid_ = -1;
    throw InputError("cannot start the firmware '" + program.string() + "': " + std::strerror(result));
  }
}

FirmwareProcess::~FirmwareProcess() {
  if (pid_ > 0 && !status_) stop(std::chrono::milliseconds(2000));
}

std::optional<int> FirmwareProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int wait_status = 0;
  if (::waitpid(pid_, &wait_status, WNOHANG) == pid_) status_ = exit_status(wait_status);
  return status_;
}

void FirmwareProcess::request_stop() {
  if (!poll() && pid_ > 0) ::kill(pid_, SIGTERM);
}

int FirmwareProcess::stop(std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  request_stop();
  const auto give_up = std::chrono::steady_clock::now() + grace;
  while (!poll() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!status_) {
    ::kill(pid_, SIGKILL);
    int wait_status = 0;
    ::waitpid(pid_, &wait_status, 0);
    status_ = exit_status(wait_status);
  }
  return *status_;
}

}  // namespace ep::hil
