// A list in running text, as the messages and pages write one: "A", "A and B", "A, B and C".
#pragma once

#include <span>
#include <string>

namespace ep {

inline std::string list_text(std::span<const std::string> items) {
  std::string text;
  for (std::size_t index = 0; index < items.size(); ++index) {
    if (index > 0) text += index + 1 == items.size() ? " and " : ", ";
    text += items[index];
  }
  return text;
}

}  // namespace ep
