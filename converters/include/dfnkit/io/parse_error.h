#pragma once
/// \file parse_error.h
/// Bad input files: one exception that says which file, which line (or byte offset for binary
/// data) and what is wrong, as one line a user can act on.

#include <cstdint>
#include <string>

#include "dfnkit/kernel/error.h"

namespace dfn::io {

/// A file that cannot be read as what it claims to be. what() reads
/// "FILE:LINE: MESSAGE" (or "FILE: byte OFFSET: MESSAGE", or "FILE: MESSAGE").
class ParseError : public dfn::kernel::InputError {
 public:
  /// line: 1-based line number, or 0 when not applicable. byte_offset: -1 when not applicable.
  ParseError(std::string file, std::int64_t line, const std::string& message,
             std::int64_t byte_offset = -1);
  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }
  std::int64_t byte_offset() const { return byte_offset_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::int64_t line_;
  std::int64_t byte_offset_;
  std::string message_;
};

/// A file that could not be opened, written or renamed.
class FileError : public dfn::kernel::Error {
 public:
  using dfn::kernel::Error::Error;
};

}  // namespace dfn::io
