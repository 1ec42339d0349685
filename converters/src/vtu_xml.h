#pragma once
// The .vtu reader's XML layer: a minimal scanner that keeps the element tree with decoded
// attributes and, for each element, where its own character data lies in the buffer
// (DataArray text can be hundreds of megabytes: it is never copied). Raw appended data is
// not scanned as XML. Private to dfnkit::converters.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dfnkit/io/parse_error.h"

namespace dfn::io::detail {

// One element: its tag, decoded attributes, and where its text and children are.
struct Element {
  std::string_view tag;
  std::vector<std::pair<std::string_view, std::string>> attributes;
  std::size_t begin = 0;                                   // offset of '<'
  std::vector<std::pair<std::size_t, std::size_t>> text;   // [begin, end) of non-blank character data
  int parent = -1;
  std::vector<int> children;

  const std::string* attribute(std::string_view name) const {
    for (const auto& [k, v] : attributes)
      if (k == name) return &v;
    return nullptr;
  }
};

// The document and its name, for located errors.
class Source {
 public:
  Source(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  std::string_view data() const { return data_; }
  const std::string& name() const { return name_; }

  std::int64_t line_of(std::size_t offset) const {
    offset = std::min(offset, data_.size());
    return 1 + std::int64_t(std::count(data_.begin(), data_.begin() + std::ptrdiff_t(offset), '\n'));
  }
  /// An error located by the line that holds byte `offset`.
  [[noreturn]] void fail_at(std::size_t offset, const std::string& msg) const {
    throw ParseError(name_, line_of(offset), msg);
  }
  /// An error located by byte offset (inside binary data, where lines mean nothing).
  [[noreturn]] void fail_byte(std::size_t offset, const std::string& msg) const {
    throw ParseError(name_, 0, msg, std::int64_t(offset));
  }
  [[noreturn]] void fail(const std::string& msg) const { throw ParseError(name_, 0, msg); }

 private:
  std::string_view data_;
  const std::string& name_;
};

// Where <AppendedData> holds its data, if the document has it.
struct Appended {
  bool present = false;
  bool raw = false;
  std::size_t begin = 0, end = 0;  // the bytes (raw) or characters (base64) after the '_'
  std::size_t element_begin = 0;
};

/// The elements of the document in `src`, the root first; fills `appended` from its
/// <AppendedData>, if any. Throws ParseError on what is not well-formed enough to read.
std::vector<Element> scan_xml(const Source& src, Appended& appended);

}  // namespace dfn::io::detail
