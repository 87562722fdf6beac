#include "host/common/candump_file.h"

#include <charconv>
#include <fstream>

#include "host/common/input_error.h"

namespace ep {
namespace {

int hex_digit(char character) {
  if (character >= '0' && character <= '9') return character - '0';
  if (character >= 'a' && character <= 'f') return character - 'a' + 10;
  if (character >= 'A' && character <= 'F') return character - 'A' + 10;
  return -1;
}

}  // namespace

std::vector<LoggedFrame> read_candump_file(const std::filesystem::path& path) {
  std::ifstream stream(path);
  if (!stream) throw InputError("cannot read candump log '" + path.string() + "'");
  std::vector<LoggedFrame> frames;
  std::string line;
  int number = 0;
  while (std::getline(stream, line)) {
    ++number;
    if (line.empty()) continue;
    // The last line without its newline: a recording cut off as it was written or copied.
    const bool cut_short = stream.eof();
    auto refuse = [&](const std::string& why) {
      if (cut_short) {
        throw InputError("candump log '" + path.string() + "' line " + std::to_string(number) +
                         " is cut short (" + why + "): the recording is truncated");
      }
      throw InputError("candump log '" + path.string() + "' line " + std::to_string(number) +
                       ": " + why + " (expected '(SECONDS) IFACE ID#HEXDATA')");
    };
    const std::size_t close = line.find(") ");
    if (line[0] != '(' || close == std::string::npos) refuse("no timestamp");
    LoggedFrame logged;
    const char* start = line.data() + 1;
    const auto [end, error] = std::from_chars(start, line.data() + close, logged.time_s);
    if (error != std::errc() || end != line.data() + close) refuse("bad timestamp");
    const std::size_t space = line.find(' ', close + 2);
    if (space == std::string::npos) refuse("no frame");
    logged.interface = line.substr(close + 2, space - close - 2);
    const std::string text = line.substr(space + 1);
    const std::size_t hash = text.find('#');
    if (hash == std::string::npos || hash == 0 || hash > 3) refuse("not a standard-id frame");
    std::uint32_t id = 0;
    for (std::size_t index = 0; index < hash; ++index) {
      const int digit = hex_digit(text[index]);
      if (digit < 0) refuse("bad id");
      id = id * 16 + std::uint32_t(digit);
    }
    const std::string data = text.substr(hash + 1);
    if (data.size() % 2 != 0 || data.size() > 16) refuse("data must be 0 to 8 bytes in hex");
    logged.frame.id = id;
    logged.frame.size = std::uint8_t(data.size() / 2);
    for (std::size_t index = 0; index < logged.frame.size; ++index) {
      const int high = hex_digit(data[2 * index]), low = hex_digit(data[2 * index + 1]);
      if (high < 0 || low < 0) refuse("bad data byte");
      logged.frame.data[index] = std::uint8_t(high * 16 + low);
    }
    frames.push_back(logged);
  }
  return frames;
}

}  // namespace ep
