#include "dfnkit/io/parse_error.h"

namespace dfn::io {

namespace {
std::string located(const std::string& file, std::int64_t line, std::int64_t offset,
                    const std::string& message) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  if (offset >= 0) return file + ": byte " + std::to_string(offset) + ": " + message;
  return file + ": " + message;
}
}  // namespace

ParseError::ParseError(std::string file, std::int64_t line, const std::string& message,
                       std::int64_t byte_offset)
    : InputError(located(file, line, byte_offset, message)),
      file_(std::move(file)),
      line_(line),
      byte_offset_(byte_offset),
      message_(message) {}

}  // namespace dfn::io
