#include "output_buffer.h"

#include <algorithm>
#include <ostream>
#include <utility>

#include "dfnkit/io/parse_error.h"

namespace dfn::io::detail {

OutputBuffer::OutputBuffer(std::ostream* os, std::string write_error)
    : os_(os), write_error_(std::move(write_error)), cap_(std::size_t(1) << 22), buf_(new char[cap_]) {}

OutputBuffer::OutputBuffer(std::size_t capacity)
    : os_(nullptr), cap_(std::max<std::size_t>(capacity, 64)), buf_(new char[cap_]) {}

void OutputBuffer::finish() {
  if (!os_) return;
  flush();
  os_->flush();
  if (!write_error_.empty() && !*os_) throw FileError(write_error_);
}

void OutputBuffer::flush() {
  if (size_ > 0) write(buf_.get(), size_);
  size_ = 0;
}

void OutputBuffer::write(const char* p, std::size_t n) {
  os_->write(p, std::streamsize(n));
  if (!write_error_.empty() && !*os_) throw FileError(write_error_);
}

void OutputBuffer::write_through(const void* data, std::size_t n) {
  flush();
  write(static_cast<const char*>(data), n);
}

void OutputBuffer::make_room(std::size_t n) {
  if (os_) {
    flush();
    if (n <= cap_) return;
  }
  // In memory, or one piece larger than the buffer: grow it.
  const std::size_t cap = std::max(2 * cap_, size_ + n);
  std::unique_ptr<char[]> b(new char[cap]);
  std::memcpy(b.get(), buf_.get(), size_);
  buf_ = std::move(b);
  cap_ = cap;
}

}  // namespace dfn::io::detail
