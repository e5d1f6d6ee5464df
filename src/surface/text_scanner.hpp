#pragma once
// Whitespace tokenizer over a file held in memory, for the text surface formats (ASCII
// STL, OBJ, OFF, ASCII PLY). Tracks line numbers for messages; numbers are parsed with
// std::from_chars (no locale, no iostream, no allocation per token).
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <system_error>

namespace octometric::surface::detail {

enum class NumberParse {
  ok,
  not_a_number,  ///< not entirely a decimal number
  not_finite,    ///< "nan", "inf", "infinity" (any case), or beyond the range of double
};

/// Parses all of `token` as a decimal floating-point number (optional sign, '+' allowed).
/// Values that underflow become 0 or subnormal, as with strtod.
NumberParse parse_double(std::string_view token, double& value);

/// Parses all of `token` as a decimal integer (optional sign); false if it is not one or
/// does not fit in 64 bits.
bool parse_int64(std::string_view token, std::int64_t& value);

/// Tokens are maximal runs of non-whitespace bytes. A token starting with the comment
/// character (if any) starts a comment that runs to the end of the line.
class TextScanner {
 public:
  /// Scans text[start..] whose first line has number `first_line`; comment = '\0' for none.
  TextScanner(std::string_view text, std::size_t start, std::int64_t first_line,
              char comment = '\0')
      : begin_(text.data()),
        p_(text.data() + start),
        end_(text.data() + text.size()),
        line_(first_line),
        token_line_(first_line),
        comment_(comment) {}

  /// The next token, crossing line ends and comments; empty at the end of the text.
  std::string_view next() {
    for (;;) {
      while (p_ != end_ && is_space(*p_)) {
        if (*p_ == '\n') ++line_;
        ++p_;
      }
      if (p_ != end_ && comment_ != '\0' && *p_ == comment_) {
        skip_line();
        continue;
      }
      return take_token();
    }
  }

  /// The next token on the current line; empty at the end of the line, at a comment or at
  /// the end of the text. Never consumes the line end.
  std::string_view next_on_line() {
    while (p_ != end_ && is_space(*p_) && *p_ != '\n') ++p_;
    if (p_ == end_ || *p_ == '\n' || (comment_ != '\0' && *p_ == comment_)) {
      token_line_ = line_;
      return {};
    }
    return take_token();
  }

  /// Skips the rest of the current line and its line end.
  void skip_line() {
    while (p_ != end_ && *p_ != '\n') ++p_;
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
  }

  /// Line of the last token returned (the current line after an empty one).
  std::int64_t line() const { return token_line_; }
  /// Byte offset of the scan position in the text.
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  /// Bytes from the scan position to the end of the text.
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  }
  std::string_view take_token() {
    token_line_ = line_;
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  std::int64_t line_;
  std::int64_t token_line_;
  char comment_;
};

namespace scanner_internal {
NumberParse parse_out_of_range(std::string_view token, double& value);
}

inline NumberParse parse_double(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  // from_chars takes '-' but not '+'; "+-1" must still fail.
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last || ec == std::errc::invalid_argument || first == last)
    return NumberParse::not_a_number;
  if (ec == std::errc::result_out_of_range)
    return scanner_internal::parse_out_of_range({first, std::size_t(last - first)}, value);
  return std::isfinite(value) ? NumberParse::ok : NumberParse::not_finite;
}

inline bool parse_int64(std::string_view token, std::int64_t& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return first != last && ptr == last && ec == std::errc();
}

}  // namespace octometric::surface::detail
