#include "host/common/list_text.h"

#include <vector>

#include <gtest/gtest.h>

namespace ep {
namespace {

TEST(ListText, JoinsWithCommasAndAFinalAnd) {
  EXPECT_EQ(list_text(std::vector<std::string>{}), "");
  EXPECT_EQ(list_text(std::vector<std::string>{"A"}), "A");
  EXPECT_EQ(list_text(std::vector<std::string>{"A", "C"}), "A and C");
  EXPECT_EQ(list_text(std::vector<std::string>{"episode", "reward", "actuator"}),
            "episode, reward and actuator");
}

}  // namespace
}  // namespace ep
