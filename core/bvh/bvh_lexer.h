// The BVH parser's lexer (bvh_parse.cpp): its limits, errors, number
// parsing and the Cursor that walks the text. Internal to the parser; like
// it, header-only GLM and the standard library only, so the fuzzer builds
// the parser alone.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

namespace mofa::bvh_lexer {

// ---------------------------------------------------------------- 1. limits
// Far above any real skeleton (mocap rigs with fingers and faces stay in the
// low hundreds) yet small enough that a hostile header cannot make us loop or
// allocate much.
inline constexpr int kMaxDepth = 256;
inline constexpr int kMaxJoints = 1024;
inline constexpr size_t kMaxNameLength = 256;
inline constexpr int64_t kMaxFrames = 100'000'000;       // > 38 days at 30 fps
inline constexpr int64_t kMaxValues = int64_t{1} << 28;  // 1 GiB of floats
inline constexpr double kMinFrameTime = 1e-6;            // 1 MHz
inline constexpr double kMaxFrameTime = 3600.0;          // one frame an hour
inline constexpr size_t kMaxFileBytes = size_t{4} << 30;

// ------------------------------------------------- 2. errors and helpers
// Thrown inside the parser only; parse_bvh turns it into "FILE:LINE: message".
struct ParseError {
  int64_t line;  // 64-bit: a 4 GiB file of line breaks has more than INT_MAX lines
  std::string message;
};

[[noreturn]] inline void fail(int64_t line, std::string message) { throw ParseError{line, std::move(message)}; }

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }
inline bool is_break(char c) { return c == '\n' || c == '\r'; }
inline bool is_separator(char c) { return is_blank(c) || is_break(c); }
// Bytes below 0x20 other than tab/CR/LF, and DEL, never occur in BVH text;
// they mean a binary or corrupt file. Bytes >= 0x80 are allowed (UTF-8 names).
inline bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f;
}

// A token for an error message: at most 32 bytes, non-printables escaped, so
// binary garbage cannot garble the terminal.
inline std::string quoted(const char* p, const char* end) {
  std::string s = "'";
  int n = 0;
  for (; p < end && !is_separator(*p) && n < 32; ++p, ++n) {
    const auto u = static_cast<unsigned char>(*p);
    if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      s += hex;
    } else {
      s += *p;
    }
  }
  if (p < end && !is_separator(*p)) s += "...";
  return s + "'";
}
inline std::string quoted(std::string_view t) { return quoted(t.data(), t.data() + t.size()); }

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'a' && x <= 'z') x = static_cast<char>(x - 'a' + 'A');
    if (y >= 'a' && y <= 'z') y = static_cast<char>(y - 'a' + 'A');
    if (x != y) return false;
  }
  return true;
}

// One whole token as a finite number; `what` names it in errors ("OFFSET
// value" -> "bad OFFSET value '1O': expected a number").
template <typename T>
inline T parse_number(std::string_view t, int64_t line, const char* what) {
  if (t.empty()) fail(line, std::string("missing ") + what);
  const char* p = t.data();
  const char* end = p + t.size();
  // from_chars rejects a leading '+', which some exporters write.
  if (*p == '+' && p + 1 < end && p[1] != '-' && p[1] != '+') ++p;
  T v{};
  const auto r = std::from_chars(p, end, v);
  if (r.ec == std::errc::result_out_of_range) fail(line, std::string(what) + " " + quoted(t) + " is out of range");
  if (r.ec != std::errc() || r.ptr != end) {
    fail(line, std::string("bad ") + what + " " + quoted(t) + ": expected " +
                   (std::is_floating_point_v<T> ? "a number" : "a whole number"));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) fail(line, std::string(what) + " " + quoted(t) + " is NaN or infinite");
  }
  return v;
}

// ------------------------------------------------------------- 3. Cursor
// Walks the text, counting lines with LF, CRLF and CR-only endings alike.
class Cursor {
 public:
  Cursor(const char* begin, const char* end)
      : p_(begin), end_(end), ends_with_break_(end > begin && is_break(end[-1])) {
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
  }

  int64_t line() const { return line_; }
  // The line to blame for "unexpected end of file": the file's last line, not
  // the empty one after its final line break.
  int64_t eof_line() const { return ends_with_break_ && line_ > 1 ? line_ - 1 : line_; }
  int64_t eof_line(int64_t line) const { return ends_with_break_ && line > 1 ? line - 1 : line; }
  const char* pos() const { return p_; }
  const char* end() const { return end_; }

  // Next token across line breaks; empty at the end of the text. Its line is
  // line() afterwards.
  std::string_view token() {
    for (;;) {
      skip_blanks();
      if (p_ == end_) return {};
      if (!skip_break()) break;
    }
    return word();
  }

  // Next token on the current line only; empty when the line has ended.
  std::string_view token_on_line() {
    skip_blanks();
    if (p_ == end_ || is_break(*p_)) return {};
    return word();
  }

  // The rest of the current line with blanks trimmed (joint names may hold
  // spaces). Leaves the cursor before the line break.
  std::string_view rest_of_line() {
    skip_blanks();
    const char* start = p_;
    while (p_ < end_ && !is_break(*p_)) {
      if (is_control(*p_)) binary_error();
      ++p_;
    }
    const char* stop = p_;
    while (stop > start && is_blank(stop[-1])) --stop;
    return {start, static_cast<size_t>(stop - start)};
  }

  // Consumes one line break if the cursor is at one.
  bool skip_break() {
    if (p_ == end_) return false;
    if (*p_ == '\n') {
      ++p_;
    } else if (*p_ == '\r') {
      ++p_;
      if (p_ < end_ && *p_ == '\n') ++p_;
    } else {
      return false;
    }
    ++line_;
    return true;
  }

  void skip_blanks() {
    while (p_ < end_ && is_blank(*p_)) ++p_;
  }

  [[noreturn]] void binary_error() const {
    char msg[96];
    std::snprintf(msg, sizeof msg, "unexpected byte 0x%02X: binary data, not BVH text",
                  static_cast<unsigned char>(*p_));
    fail(line_, msg);
  }

  // The hot loop hands the cursor over and back.
  void jump(const char* p, int64_t line) {
    p_ = p;
    line_ = line;
  }

 private:
  std::string_view word() {
    if (is_control(*p_)) binary_error();
    const char* start = p_;
    while (p_ < end_ && !is_separator(*p_) && !is_control(*p_)) ++p_;
    return {start, static_cast<size_t>(p_ - start)};
  }

  const char* p_;
  const char* end_;
  bool ends_with_break_;
  int64_t line_ = 1;
};

}  // namespace mofa::bvh_lexer
