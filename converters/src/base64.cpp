#include "base64.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "dfnkit/io/parse_error.h"

namespace dfn::io::detail {

namespace {

constexpr const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// Quanta encoded per request for room: large enough to amortize it, small enough to keep
// the room far below the buffer's size.
constexpr std::size_t kPieceQuanta = std::size_t(1) << 16;

char* triple(char* o, unsigned a, unsigned b, unsigned c) {
  o[0] = kAlphabet[a >> 2];
  o[1] = kAlphabet[((a & 3) << 4) | (b >> 4)];
  o[2] = kAlphabet[((b & 15) << 2) | (c >> 6)];
  o[3] = kAlphabet[c & 63];
  return o + 4;
}

}  // namespace

void Base64Encoder::add(const unsigned char* p, std::size_t n) {
  std::size_t i = 0;
  while (carry_n_ > 0 && carry_n_ < 3 && i < n) carry_[carry_n_++] = p[i++];
  if (carry_n_ == 3) {
    out_.done(triple(out_.room(4), carry_[0], carry_[1], carry_[2]));
    carry_n_ = 0;
  } else if (carry_n_ > 0) {
    return;
  }
  while (n - i >= 3) {
    const std::size_t quanta = std::min((n - i) / 3, kPieceQuanta);
    char* o = out_.room(4 * quanta);
    for (std::size_t q = 0; q < quanta; ++q, i += 3) o = triple(o, p[i], p[i + 1], p[i + 2]);
    out_.done(o);
  }
  for (; i < n; ++i) carry_[carry_n_++] = p[i];
}

void Base64Encoder::finish() {
  char* o = out_.room(4);
  if (carry_n_ == 1) {
    *o++ = kAlphabet[carry_[0] >> 2];
    *o++ = kAlphabet[(carry_[0] & 3) << 4];
    *o++ = '=';
    *o++ = '=';
  } else if (carry_n_ == 2) {
    *o++ = kAlphabet[carry_[0] >> 2];
    *o++ = kAlphabet[((carry_[0] & 3) << 4) | (carry_[1] >> 4)];
    *o++ = kAlphabet[(carry_[1] & 15) << 2];
    *o++ = '=';
  }
  out_.done(o);
  carry_n_ = 0;
}

Base64Decoder::Base64Decoder(std::string_view text, const std::string& name, TextRuns runs)
    : s_(text), name_(name), runs_(std::move(runs)) {
  if (!runs_.empty()) pos_ = runs_[0].first;
}

std::size_t Base64Decoder::chars_left() const {
  std::size_t c = 0;
  for (std::size_t r = run_; r < runs_.size(); ++r) c += runs_[r].second - (r == run_ ? pos_ : runs_[r].first);
  return c;
}

void Base64Decoder::fail_truncated(std::size_t at, const std::string& what) const {
  throw ParseError(name_, 0, what + ": base64 data ends early (truncated?)", std::int64_t(at));
}

void Base64Decoder::fail_character(std::size_t at, char c, const std::string& what) const {
  const unsigned char u = static_cast<unsigned char>(c);
  const char shown = (u >= 0x20 && u < 0x7f) ? c : '?';
  throw ParseError(name_, 0, what + ": \"" + shown + "\" is not base64", std::int64_t(at));
}

inline int Base64Decoder::value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

inline bool Base64Decoder::next_char(char& c, std::size_t& at) {
  while (run_ < runs_.size()) {
    if (pos_ >= runs_[run_].second) {
      if (++run_ < runs_.size()) pos_ = runs_[run_].first;
      continue;
    }
    c = s_[pos_];
    at = pos_++;
    if (!(c == ' ' || c == '\t' || c == '\n' || c == '\r')) return true;  // XML whitespace is skipped
  }
  return false;
}

inline void Base64Decoder::quantum(const std::string& what) {
  int v[4];
  int pad = 0;
  std::size_t first = pos_;
  // Unrolled, the decoding is a fifth faster; GCC 12 does not unroll it by itself.
#pragma GCC unroll 4
  for (int i = 0; i < 4; ++i) {
    char c;
    std::size_t at;
    if (!next_char(c, at)) fail_truncated(first, what);
    if (i == 0) first = at;
    if (c == '=' && i >= 2) {
      v[i] = 0;
      ++pad;
      continue;
    }
    if (pad > 0 || (v[i] = value(c)) < 0) fail_character(at, c, what);
  }
  const std::uint32_t w = (std::uint32_t(v[0]) << 18) | (std::uint32_t(v[1]) << 12) |
                          (std::uint32_t(v[2]) << 6) | std::uint32_t(v[3]);
  pending_[0] = (unsigned char)(w >> 16);
  pending_[1] = (unsigned char)(w >> 8);
  pending_[2] = (unsigned char)w;
  pend_n_ = avail_ = 3 - pad;
}

void Base64Decoder::read(std::size_t n, unsigned char* dst, const std::string& what) {
  while (n > 0) {
    if (avail_ == 0) quantum(what);
    const std::size_t k = std::min<std::size_t>(n, std::size_t(avail_));
    std::memcpy(dst, pending_ + (pend_n_ - avail_), k);
    dst += k;
    avail_ -= int(k);
    n -= k;
  }
}

}  // namespace dfn::io::detail
