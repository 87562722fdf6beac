// A strict JSON reader (RFC 8259 syntax) over text held in memory, one value at a time: no
// heap, no exceptions, so configuration files can be read with the same code on the host and
// on the robot. The caller walks the document (begin_object / next_member / read_number ...);
// the first syntax or type error stops the reader and is kept with its byte offset.
//
// Strings are returned as the raw text between the quotes: escapes are checked but not decoded,
// which is enough for keys and identifiers (compare them with plain ASCII).
#pragma once

#include <array>
#include <charconv>
#include <cstddef>
#include <string_view>

namespace ep::util {

class JsonReader {
 public:
  enum class Kind { object, array, string, number, literal, end, invalid };

  explicit JsonReader(std::string_view text) : text_(text) {}

  bool failed() const { return error_ != nullptr; }
  const char* error() const { return error_; }  // nullptr while nothing failed
  std::size_t error_offset() const { return error_offset_; }
  std::size_t offset() const { return position_; }

  // The kind of the next value (whitespace skipped); `end` when only whitespace is left.
  Kind peek() {
    skip_whitespace();
    if (position_ >= text_.size()) return Kind::end;
    const char next = text_[position_];
    if (next == '{') return Kind::object;
    if (next == '[') return Kind::array;
    if (next == '"') return Kind::string;
    if (next == '-' || (next >= '0' && next <= '9')) return Kind::number;
    if (next == 't' || next == 'f' || next == 'n') return Kind::literal;
    return Kind::invalid;
  }

  bool begin_object() { return open('{', "expected an object"); }
  bool begin_array() { return open('[', "expected an array"); }

  // The next member of the object being read: true with its key, positioned at its value;
  // false at the closing brace (consumed) or on an error.
  bool next_member(std::string_view& key) {
    if (!next_item('}')) return false;
    if (!read_string(key)) return false;
    skip_whitespace();
    if (!consume(':')) return fail("expected ':' after a key");
    return true;
  }

  // Whether another element of the array being read follows (positioned at it); false at the
  // closing bracket (consumed) or on an error.
  bool next_element() { return next_item(']'); }

  bool read_number(double& value) {
    if (peek() != Kind::number) return fail("expected a number");
    const std::size_t start = position_;
    while (position_ < text_.size() && is_number_char(text_[position_])) ++position_;
    const char* first = text_.data() + start;
    const char* last = text_.data() + position_;
    const auto [end, status] = std::from_chars(first, last, value);
    if (status != std::errc() || end != last || !valid_number_syntax(first, last)) {
      position_ = start;
      return fail("malformed number");
    }
    return true;
  }

  bool read_string(std::string_view& value) {
    if (peek() != Kind::string) return fail("expected a string");
    const std::size_t start = ++position_;
    while (position_ < text_.size() && text_[position_] != '"') {
      const char next = text_[position_];
      if (static_cast<unsigned char>(next) < 0x20) return fail("control character in a string");
      if (next == '\\') {
        if (position_ + 1 >= text_.size() ||
            std::string_view("\"\\/bfnrtu").find(text_[position_ + 1]) == std::string_view::npos) {
          return fail("bad escape in a string");
        }
        ++position_;
      }
      ++position_;
    }
    if (position_ >= text_.size()) return fail("unterminated string");
    value = text_.substr(start, position_ - start);
    ++position_;
    return true;
  }

  // Skips one value of any kind, nested ones included.
  bool skip_value() {
    switch (peek()) {
      case Kind::object: {
        if (!begin_object()) return false;
        std::string_view key;
        while (next_member(key)) {
          if (!skip_value()) return false;
        }
        return !failed();
      }
      case Kind::array: {
        if (!begin_array()) return false;
        while (next_element()) {
          if (!skip_value()) return false;
        }
        return !failed();
      }
      case Kind::string: {
        std::string_view text;
        return read_string(text);
      }
      case Kind::number: {
        double number = 0;
        return read_number(number);
      }
      case Kind::literal:
        for (const std::string_view word : {"true", "false", "null"}) {
          if (text_.substr(position_, word.size()) == word) {
            position_ += word.size();
            return true;
          }
        }
        return fail("unknown literal");
      case Kind::end: return fail("unexpected end of the text");
      case Kind::invalid: break;
    }
    return fail("unexpected character");
  }

  // True when only whitespace is left; an error otherwise.
  bool finish() {
    if (peek() != Kind::end) return fail("text after the document");
    return !failed();
  }

 private:
  static constexpr std::size_t kMaxDepth = 16;

  static bool is_number_char(char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
  }

  // JSON's number grammar, which is stricter than from_chars: no leading zeros, digits on both
  // sides of the point.
  static bool valid_number_syntax(const char* first, const char* last) {
    const char* at = first;
    auto digits = [&] {
      const char* start = at;
      while (at < last && *at >= '0' && *at <= '9') ++at;
      return at - start;
    };
    if (at < last && *at == '-') ++at;
    if (at < last && *at == '0') {
      ++at;
    } else if (digits() == 0) {
      return false;
    }
    if (at < last && *at == '.') {
      ++at;
      if (digits() == 0) return false;
    }
    if (at < last && (*at == 'e' || *at == 'E')) {
      ++at;
      if (at < last && (*at == '+' || *at == '-')) ++at;
      if (digits() == 0) return false;
    }
    return at == last;
  }

  void skip_whitespace() {
    while (position_ < text_.size() &&
           (text_[position_] == ' ' || text_[position_] == '\t' || text_[position_] == '\n' ||
            text_[position_] == '\r')) {
      ++position_;
    }
  }

  bool consume(char expected) {
    if (position_ < text_.size() && text_[position_] == expected) {
      ++position_;
      return true;
    }
    return false;
  }

  bool open(char bracket, const char* problem) {
    if (failed()) return false;
    skip_whitespace();
    if (!consume(bracket)) return fail(problem);
    if (depth_ >= kMaxDepth) return fail("nested too deeply");
    first_item_[depth_++] = true;
    return true;
  }

  // Before an item of the innermost container: the comma, or the closing `bracket`.
  bool next_item(char bracket) {
    if (failed() || depth_ == 0) return fail("not inside an object or array");
    skip_whitespace();
    if (consume(bracket)) {
      --depth_;
      return false;
    }
    if (!first_item_[depth_ - 1]) {
      if (!consume(',')) return fail(bracket == '}' ? "expected ',' or '}'" : "expected ',' or ']'");
      skip_whitespace();
      if (position_ < text_.size() && text_[position_] == bracket) {
        return fail("trailing comma");
      }
    }
    first_item_[depth_ - 1] = false;
    return true;
  }

  bool fail(const char* problem) {
    if (error_ == nullptr) {
      error_ = problem;
      error_offset_ = position_;
    }
    return false;
  }

  std::string_view text_;
  std::size_t position_ = 0;
  std::array<bool, kMaxDepth> first_item_{};
  std::size_t depth_ = 0;
  const char* error_ = nullptr;
  std::size_t error_offset_ = 0;
};

}  // namespace ep::util
