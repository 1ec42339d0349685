#pragma once
// The .msh reader's scanning primitives: ASCII tokens and binary words read in place, with
// the file's locations for messages (a line in ASCII files, a byte offset in binary ones).
// Defined here, inline, because the readers' per-node and per-element loops call them.
// Private to dfnkit::converters.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "dfnkit/io/msh.h"
#include "dfnkit/io/parse_error.h"
#include "msh_common.h"

namespace dfn::io::detail {

inline u32 bswap32(u32 v) { return __builtin_bswap32(v); }
inline u64 bswap64(u64 v) { return __builtin_bswap64(v); }

// The reader (msh_read.cpp) derives from it and adds the sections.
class MshScanner {
 public:
  MshScanner(std::string_view data, const std::string& name, const ProgressCallback& progress)
      : b_(data.data()), e_(data.data() + data.size()), p_(b_), name_(name), progress_(progress) {
    has_progress_ = bool(progress_);
    step_ = std::max<std::size_t>(data.size() / 100, 1);
    next_report_ = has_progress_ ? b_ : e_;
  }

 protected:
  static bool is_space(char c) {
    return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f';
  }

  // ----- errors and locations
  [[noreturn]] void fail(const char* at, const std::string& message) const {
    if (binary_) throw ParseError(name_, 0, message, i64(at - b_));
    throw ParseError(name_, 1 + i64(std::count(b_, at, '\n')), message);
  }

  // The token at `at`, quoted and shortened, for messages.
  std::string describe(const char* at) const {
    if (at >= e_) return "the end of the file";
    const char* q = at;
    while (q < e_ && !is_space(*q) && q - at < 40) ++q;
    if (q == at) return "a blank";
    std::string s(at, q);
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + s + (q < e_ && !is_space(*q) ? "...'" : "'");
  }

  [[noreturn]] void fail_expected(const char* at, const char* what) const {
    std::string m = std::string("expected ") + what + ", found " + describe(at);
    if (at < e_ && *at == '$')
      m += " (the section ends before its declared count: wrong count or truncated file?)";
    else if (at >= e_)
      m += " (truncated file?)";
    fail(at, m);
  }

  // "WHAT TOKEN WHY" and "WHAT VALUE WHY", apart so that the number readers stay small
  // enough to be inlined in the readers' loops.
  [[noreturn]] void fail_token(const char* at, const char* what, const char* why) const {
    fail(at, std::string(what) + " " + describe(at) + why);
  }
  [[noreturn]] void fail_number(const char* at, const char* what, i64 v, const char* why) const {
    fail(at, std::string(what) + " " + std::to_string(v) + why);
  }

  void tick() {
    if (p_ >= next_report_ && has_progress_) {
      progress_(double(p_ - b_) / double(std::max<std::ptrdiff_t>(e_ - b_, 1)));
      next_report_ = p_ + step_;
    }
  }

  // ----- ASCII primitives
  void skip_ws_ascii() {
    if (!binary_) skip_ws();
  }
  void skip_ws() {
    while (p_ < e_ && is_space(*p_)) ++p_;
  }

  // The rest of the current line (a section header), trimmed; p_ moves past its '\n'.
  std::string header_line() {
    const char* start = p_ + 1;
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', std::size_t(e_ - p_)));
    const char* end = nl ? nl : e_;
    p_ = nl ? nl + 1 : e_;
    const char* t = end;
    while (t > start && is_space(t[-1])) --t;
    return std::string(start, t);
  }

  // Spaces, tabs and a '\r' up to and including the '\n' ending a line that binary data
  // follows (Gmsh reads such lines whole, so the data starts right after the '\n').
  void line_end() {
    while (p_ < e_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    if (p_ == e_) fail(p_, "the file ends where binary data should start (truncated file?)");
    if (*p_ != '\n') fail(p_, "expected the end of the line before binary data, found " + describe(p_));
    ++p_;
  }

  // read_int and read_tag are always inlined: the readers' loops call them per number, and
  // GCC 12 does not always inline them there by itself (a call each costs a few per cent).
  [[gnu::always_inline]] i64 read_int(const char* what) {
    skip_ws();
    const char* s = p_;
    const char* q = p_;
    bool neg = false;
    if (q < e_ && (*q == '-' || *q == '+')) neg = *q++ == '-';
    const char* digits = q;
    u64 v = 0;
    while (q < e_ && unsigned(*q - '0') < 10 && q - digits < 18) v = v * 10 + unsigned(*q++ - '0');
    while (q < e_ && unsigned(*q - '0') < 10) {  // long numbers: check for overflow
      if (v > (u64(std::numeric_limits<i64>::max()) - unsigned(*q - '0')) / 10)
        fail_token(s, what, " is out of range");
      v = v * 10 + unsigned(*q++ - '0');
    }
    if (q == digits || (q < e_ && !is_space(*q))) fail_expected(s, what);
    p_ = q;
    return neg ? -i64(v) : i64(v);
  }

  int read_int32(const char* what) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v < std::numeric_limits<i32>::min() || v > kInt32Max)
      fail_number(s, what, v, " does not fit in an int");
    return int(v);
  }

  // A positive tag.
  [[gnu::always_inline]] i64 read_tag(const char* what) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v <= 0) fail_number(s, what, v, " is not positive");
    return v;
  }

  double read_double(const char* what) {
    skip_ws();
    const char* s = p_;
    const char* q = s;
    if (q < e_ && *q == '+') ++q;  // from_chars takes no '+'
    double v = 0;
    auto [ptr, ec] = std::from_chars(q, e_, v);
    if (ec == std::errc::result_out_of_range) {
      // Overflow is an error; underflow reads as strtod gives it (zero or subnormal).
      char buf[80];
      const std::size_t n = std::min<std::size_t>(std::size_t(ptr - s), sizeof buf - 1);
      std::memcpy(buf, s, n);
      buf[n] = 0;
      v = std::strtod(buf, nullptr);
      if (std::isinf(v)) fail_token(s, what, " is out of the range of doubles");
    } else if (ec != std::errc()) {
      fail_expected(s, what);
    }
    if (ptr < e_ && !is_space(*ptr)) fail_expected(s, what);
    p_ = ptr;
    return v;
  }

  // A count of items of at least `min_bytes` bytes each, checked against what is left.
  u64 read_count(const char* what, u64 min_bytes) {
    skip_ws();
    const char* s = p_;
    const i64 v = read_int(what);
    if (v < 0) fail_number(s, what, v, " is negative");
    check_count(s, u64(v), min_bytes, what);
    return u64(v);
  }

  void check_count(const char* at, u64 n, u64 min_bytes, const char* what) const {
    // Small counts allocate little; their truncation shows up as a missing item instead.
    const u64 left = u64(e_ - p_);
    if (n > 1024 && min_bytes > 0 && n > left / min_bytes)
      fail(at, std::string(what) + " " + std::to_string(n) +
                   " is more than the rest of the file can hold (" + std::to_string(left) +
                   " bytes left): wrong count or truncated file");
  }

  // A double-quoted string on the current line (or, leniently, a bare word).
  std::string read_quoted(const char* what) {
    skip_ws();
    if (p_ == e_) fail_expected(p_, what);
    if (*p_ != '"') {
      const char* s = p_;
      while (p_ < e_ && !is_space(*p_)) ++p_;
      return std::string(s, p_);
    }
    const char* s = p_ + 1;
    const char* q = s;
    while (q < e_ && *q != '"' && *q != '\n') ++q;
    if (q == e_ || *q != '"') fail(p_, std::string(what) + " has no closing double quote");
    p_ = q + 1;
    return std::string(s, q);
  }

  bool at_token(std::string_view tok) const {
    if (std::size_t(e_ - p_) < tok.size() || std::memcmp(p_, tok.data(), tok.size()) != 0) return false;
    const char* q = p_ + tok.size();
    return q == e_ || is_space(*q);
  }

  void expect_end(const std::string& section, const char* hint) {
    skip_ws();
    const std::string tok = "$End" + section;
    if (p_ == e_) fail(p_, "the file ends inside $" + section + " (no " + tok + "): truncated file?");
    if (!at_token(tok)) fail(p_, "expected " + tok + ", found " + describe(p_) + hint);
    p_ += tok.size();
  }

  void skip_section(const std::string& section, const char* at) {
    const std::string tok = "$End" + section;
    const std::string_view rest(p_, std::size_t(e_ - p_));
    std::size_t from = 0;
    for (;;) {
      const std::size_t k = rest.find(tok, from);
      if (k == std::string_view::npos)
        fail(at, "section $" + section + " has no " + tok + " (truncated file?)");
      const char* q = p_ + k;
      const char* after = q + tok.size();
      if ((q == b_ || q[-1] == '\n') && (after == e_ || is_space(*after))) {
        p_ = after;
        return;
      }
      from = k + 1;
    }
  }

  // ----- binary primitives
  void need(u64 bytes, const char* what) const {
    if (bytes > u64(e_ - p_))
      fail(p_, std::string("the file ends inside ") + what + " (" + std::to_string(bytes) +
                   " bytes needed, " + std::to_string(e_ - p_) + " left): truncated file?");
  }
  // Byte count of n items of `size` bytes, or fail when it overflows or exceeds the file.
  void need_items(u64 n, u64 size, const char* what) const {
    if (size == 0 || n <= u64(e_ - p_) / size) return;
    need(n <= std::numeric_limits<u64>::max() / size ? n * size : std::numeric_limits<u64>::max(), what);
  }
  i32 load_i32(const char* q) const {
    u32 v;
    std::memcpy(&v, q, 4);
    return i32(swap_ ? bswap32(v) : v);
  }
  u64 load_u64(const char* q) const {
    u64 v;
    std::memcpy(&v, q, 8);
    return swap_ ? bswap64(v) : v;
  }
  double load_f64(const char* q) const { return std::bit_cast<double>(load_u64(q)); }
  i32 get_i32() {
    const i32 v = load_i32(p_);
    p_ += 4;
    return v;
  }
  u64 get_u64() {
    const u64 v = load_u64(p_);
    p_ += 8;
    return v;
  }
  double get_f64() {
    const double v = load_f64(p_);
    p_ += 8;
    return v;
  }
  // A binary size_t tag: positive and within int64.
  i64 get_tag(const char* what) {
    const char* at = p_;
    const u64 v = get_u64();
    if (v == 0 || v > u64(std::numeric_limits<i64>::max()))
      fail(at, std::string(what) + " " + std::to_string(v) + " is not a positive 63-bit tag");
    return i64(v);
  }
  // A binary count: within the bytes left at `min_bytes` each.
  u64 get_count(const char* what, u64 min_bytes) {
    const char* at = p_;
    const u64 v = get_u64();
    check_count(at, v, min_bytes, what);
    return v;
  }

  const char* b_;  // the file: [b_, e_), read at p_
  const char* e_;
  const char* p_;
  const std::string& name_;
  ProgressCallback progress_;
  bool has_progress_ = false;
  std::size_t step_ = 1;  // progress every 1 % of the bytes
  const char* next_report_;
  bool binary_ = false, swap_ = false;  // as $MeshFormat says: binary data, in the other byte order
};

}  // namespace dfn::io::detail
