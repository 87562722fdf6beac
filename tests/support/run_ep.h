// Runs a built program for CLI tests, capturing stdout, stderr and the exit code. EP_PROGRAM
// (the path of the built `ep`) comes from the build for run_ep().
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

// Runs `PROGRAM ARGUMENTS` through the shell.
inline ProgramRun run_program(const std::string& program, const std::string& arguments) {
  TemporaryDirectory directory;
  const auto error_path = directory.path() / "stderr";
  const std::string command = program + " " + arguments + " 2>" + error_path.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "", "popen failed"};
  std::string out;
  char buffer[4096];
  while (std::size_t count = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, count);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, read_file(error_path)};
}

#ifdef EP_PROGRAM
// Runs `ep ARGUMENTS` through the shell.
inline ProgramRun run_ep(const std::string& arguments) { return run_program(EP_PROGRAM, arguments); }
#endif

}  // namespace ep::test
