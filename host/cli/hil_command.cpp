// `ep hil ...`: runs the HIL harness, the program ep-hil installed beside ep. The harness lives
// in hil/ (it plays the robot and runs the firmware as a program), so ep hands over to it
// rather than linking it: host/ never depends on hil/ (docs/design.md section 4.2).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "host/cli/commands.h"
#include "host/common/input_error.h"

namespace ep::cli {

int run_hil(std::span<const std::string> arguments) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw InputError("cannot find the ep program's folder to start ep-hil: " + error.message());
  const std::filesystem::path harness = self.parent_path() / "ep-hil";
  std::vector<std::string> storage = {harness.string()};
  storage.insert(storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  ::execv(harness.c_str(), argv.data());
  throw InputError("cannot start the HIL harness '" + harness.string() + "': " +
                   std::strerror(errno) + " (it is built with the host tools)");
}

}  // namespace ep::cli
