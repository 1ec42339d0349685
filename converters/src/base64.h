#pragma once
// Base64 for .vtu's binary DataArrays and appended data, both ways. Private to
// dfnkit::converters.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "output_buffer.h"

namespace dfn::io::detail {

/// Encodes into an OutputBuffer as bytes come (no intermediate string); finish() pads.
class Base64Encoder {
 public:
  explicit Base64Encoder(OutputBuffer& out) : out_(out) {}
  void add(const unsigned char* p, std::size_t n);
  void finish();

 private:
  OutputBuffer& out_;
  unsigned char carry_[3] = {0, 0, 0};  // bytes waiting for a whole quantum
  int carry_n_ = 0;
};

/// Half-open ranges of character offsets into a text.
using TextRuns = std::vector<std::pair<std::size_t, std::size_t>>;

/// Decodes base64 held in runs of `text` (a DataArray's text can be split by comments or
/// CDATA); whitespace is skipped and a padded quantum may be followed by more data (VTK
/// encodes the block header and the data apart, or together). Errors are ParseErrors of
/// file `name`, located by byte offset.
class Base64Decoder {
 public:
  Base64Decoder(std::string_view text, const std::string& name, TextRuns runs);

  /// Characters left (an upper bound of 3/4 as many bytes).
  std::size_t chars_left() const;

  /// Decodes exactly n bytes into dst, or throws; `what` names the data for messages.
  void read(std::size_t n, unsigned char* dst, const std::string& what);

 private:
  static int value(char c);  // of a base64 digit, or -1
  bool next_char(char& c, std::size_t& at);
  void quantum(const std::string& what);
  [[noreturn]] void fail_truncated(std::size_t at, const std::string& what) const;
  [[noreturn]] void fail_character(std::size_t at, char c, const std::string& what) const;

  std::string_view s_;
  const std::string& name_;
  TextRuns runs_;
  std::size_t run_ = 0, pos_ = 0;
  unsigned char pending_[3] = {0, 0, 0};
  int pend_n_ = 0, avail_ = 0;
};

}  // namespace dfn::io::detail
