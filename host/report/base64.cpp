#include "host/report/base64.h"

namespace ep::report {

std::string base64_encode(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string encoded;
  encoded.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t index = 0;
  for (; index + 2 < bytes.size(); index += 3) {
    const unsigned value = (unsigned(static_cast<unsigned char>(bytes[index])) << 16) |
                           (unsigned(static_cast<unsigned char>(bytes[index + 1])) << 8) |
                           unsigned(static_cast<unsigned char>(bytes[index + 2]));
    encoded += kAlphabet[(value >> 18) & 63];
    encoded += kAlphabet[(value >> 12) & 63];
    encoded += kAlphabet[(value >> 6) & 63];
    encoded += kAlphabet[value & 63];
  }
  const std::size_t rest = bytes.size() - index;
  if (rest > 0) {
    unsigned value = unsigned(static_cast<unsigned char>(bytes[index])) << 16;
    if (rest == 2) value |= unsigned(static_cast<unsigned char>(bytes[index + 1])) << 8;
    encoded += kAlphabet[(value >> 18) & 63];
    encoded += kAlphabet[(value >> 12) & 63];
    encoded += rest == 2 ? kAlphabet[(value >> 6) & 63] : '=';
    encoded += '=';
  }
  return encoded;
}

}  // namespace ep::report
