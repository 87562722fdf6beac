// The weights file as a C header, for targets that compile their controller in: the file's
// bytes as an array, so the firmware checks it with the same reader as a file from disk.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace ep {

// `summary`: lines for the header's comment (what was exported, from where).
std::string weights_c_header(std::span<const std::uint8_t> file, const std::string& summary);

}  // namespace ep
