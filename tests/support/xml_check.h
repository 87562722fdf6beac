// Checks generated SVG and HTML with xmllint (Debian libxml2-utils): the report tests check
// that what the generators write parses, not only that it contains some text. The report page
// is polyglot HTML5 (also well-formed XML), so both are checked as XML.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

#include "tests/support/temporary_directory.h"

namespace ep::test {

struct XmlCheck {
  bool valid;
  std::string messages;  // xmllint's complaints, empty when valid
};

// Fails on any error or warning.
inline XmlCheck check_well_formed(const std::string& content) {
  TemporaryDirectory directory;
  const std::filesystem::path file = directory.write("document.xml", content);
  const std::string command = "xmllint --noout " + file.string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {false, "cannot run xmllint"};
  std::string messages;
  char buffer[4096];
  while (std::size_t count = std::fread(buffer, 1, sizeof buffer, pipe)) {
    messages.append(buffer, count);
  }
  const int status = pclose(pipe);
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0 && messages.empty();
  return {clean, messages};
}

}  // namespace ep::test
