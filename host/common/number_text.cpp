#include "host/common/number_text.h"

#include <cstdio>

namespace ep {

std::string fixed_text(double value, int decimals, int width) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%*.*f", width, decimals, value);
  std::string text = buffer;
  // A tiny negative value prints as "-0.00"; drop that sign.
  const std::size_t minus = text.find('-');
  if (minus != std::string::npos && text.find_first_of("123456789") == std::string::npos) {
    text.replace(minus, 1, width > 0 ? " " : "");
  }
  return text;
}

}  // namespace ep
