// Runs the built `ep` program for CLI tests, capturing stdout, stderr and the exit code.
// EP_PROGRAM (the path of the built binary) comes from the build.
#pragma once

#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "tests/support/temporary_directory.h"

namespace ep::test {

struct ProgramRun {
  int exit_code;
  std::string out;
  std::string error;
};

// Runs `ep ARGUMENTS` through the shell.
inline ProgramRun run_ep(const std::string& arguments) {
  TemporaryDirectory directory;
  const auto error_path = directory.path() / "stderr";
  const std::string command =
      std::string(EP_PROGRAM) + " " + arguments + " 2>" + error_path.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "", "popen failed"};
  std::string out;
  char buffer[4096];
  while (std::size_t count = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, count);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, read_file(error_path)};
}

}  // namespace ep::test
