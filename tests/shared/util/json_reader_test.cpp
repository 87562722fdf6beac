// The strict JSON reader (shared/util/json_reader.h): it walks what RFC 8259 allows, refuses
// what it does not with the byte where it stopped, and never reads past its text.
#include "shared/util/json_reader.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace ep::util {
namespace {

bool skips_whole(std::string_view text) {
  JsonReader reader(text);
  return reader.skip_value() && reader.finish();
}

TEST(JsonReader, WalksObjectsArraysAndNumbers) {
  JsonReader reader(R"( {"a": [1, -2.5e3, 0.25], "b": {"c": "text"}, "d": true} )");
  ASSERT_TRUE(reader.begin_object());
  std::string_view key;
  ASSERT_TRUE(reader.next_member(key));
  EXPECT_EQ(key, "a");
  ASSERT_TRUE(reader.begin_array());
  double values[3] = {};
  for (double& value : values) {
    ASSERT_TRUE(reader.next_element());
    ASSERT_TRUE(reader.read_number(value));
  }
  EXPECT_FALSE(reader.next_element());
  EXPECT_DOUBLE_EQ(values[1], -2500.0);
  EXPECT_DOUBLE_EQ(values[2], 0.25);
  ASSERT_TRUE(reader.next_member(key));
  EXPECT_EQ(key, "b");
  ASSERT_TRUE(reader.skip_value());
  ASSERT_TRUE(reader.next_member(key));
  EXPECT_EQ(key, "d");
  ASSERT_TRUE(reader.skip_value());
  EXPECT_FALSE(reader.next_member(key));
  EXPECT_TRUE(reader.finish());
  EXPECT_FALSE(reader.failed());
}

TEST(JsonReader, AcceptsWhatJsonAllows) {
  for (const char* text : {"{}", "[]", "0", "-0.5", "1e-7", "1E+2", "\"a\\\"b\\u00e9\"", "null",
                           "[[[]]]", "{\"a\":{\"b\":[1,{}]}}", " \t\r\n[1 , 2]\n"}) {
    EXPECT_TRUE(skips_whole(text)) << text;
  }
}

TEST(JsonReader, RefusesWhatJsonDoesNot) {
  for (const char* text : {"", "{", "[1,]", "{\"a\":1,}", "{\"a\" 1}", "01", "1.", ".5", "+1",
                           "1e", "nan", "Infinity", "'a'", "\"a", "\"\\x\"", "{a:1}", "[1 2]",
                           "tru", "[1]]", "{} {}", "\"\x01\""}) {
    JsonReader reader(text);
    EXPECT_FALSE(reader.skip_value() && reader.finish()) << text;
    EXPECT_TRUE(reader.failed()) << text;
    EXPECT_LE(reader.error_offset(), std::string_view(text).size()) << text;
  }
}

// Property: every prefix and every one-byte corruption of a valid document is either read or
// refused, never read past its end (run under the sanitizers in the sanitize preset).
TEST(JsonReader, PrefixesAndCorruptionsEndInAnAnswer) {
  const std::string document =
      R"({"format": "ep-actuators", "ranges": {"kp": [0, 500]}, "list": [1, 2.5, -3e2], "x": null})";
  for (std::size_t size = 0; size <= document.size(); ++size) {
    JsonReader reader(std::string_view(document).substr(0, size));
    const bool whole = reader.skip_value() && reader.finish();
    EXPECT_EQ(whole, size == document.size()) << size;
  }
  std::mt19937 random(20261215);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string corrupted = document;
    corrupted[random() % corrupted.size()] = char(random() % 128);
    JsonReader reader(corrupted);
    const bool whole = reader.skip_value() && reader.finish();
    EXPECT_NE(whole, reader.failed());
  }
}

}  // namespace
}  // namespace ep::util
