#pragma once
// The writers' output layer (.msh and .vtu): text is formatted with std::to_chars and bytes
// copied straight into one large buffer, which goes to the stream in big writes (a stream call
// per value would cost more than the formatting), or is kept whole for the *_buffer functions.
// Private to dfnkit::converters.

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

namespace dfn::io::detail {

class OutputBuffer {
 public:
  /// To `os`, or, when it is null, kept in memory for take(). When `write_error` is given, a
  /// failed write throws FileError(write_error) at once; otherwise the owner of the stream
  /// checks it (AtomicOutputFile::commit does).
  explicit OutputBuffer(std::ostream* os, std::string write_error = {});
  /// In memory, starting with room for `capacity` bytes.
  explicit OutputBuffer(std::size_t capacity);

  /// Room for n more bytes: write there, then call done() with the end pointer.
  char* room(std::size_t n) {
    if (size_ + n > cap_) make_room(n);
    return buf_.get() + size_;
  }
  void done(char* end) { size_ = std::size_t(end - buf_.get()); }

  /// Bytes as they are; blocks over half the buffer go to the stream without a copy.
  void bytes(const void* data, std::size_t n) {
    if (os_ && n > cap_ / 2) return write_through(data, n);
    char* p = room(n);
    std::memcpy(p, data, n);
    done(p + n);
  }
  void put(std::string_view s) { bytes(s.data(), s.size()); }
  /// A scalar's native bytes.
  template <class T>
  void raw(T v) {
    char* p = room(sizeof v);
    std::memcpy(p, &v, sizeof v);
    done(p + sizeof v);
  }

  /// Hands what is buffered to the stream and flushes it.
  void finish();
  /// The whole output (in-memory buffers only).
  std::string take() const { return std::string(buf_.get(), size_); }
  /// What is buffered (in-memory buffers only), and forgetting it (the room stays).
  const char* data() const { return buf_.get(); }
  std::size_t size() const { return size_; }
  void clear() { size_ = 0; }

 private:
  void flush();
  void write(const char* p, std::size_t n);
  void write_through(const void* data, std::size_t n);
  void make_room(std::size_t n);

  std::ostream* os_;
  std::string write_error_;
  std::size_t cap_;
  std::unique_ptr<char[]> buf_;
  std::size_t size_ = 0;
};

/// std::to_chars into room the caller made (24 bytes for any int64, 32 for any double: the
/// shortest text that reads back as the same value).
inline char* put_int(char* p, std::int64_t v) { return std::to_chars(p, p + 24, v).ptr; }
inline char* put_double(char* p, double v) { return std::to_chars(p, p + 32, v).ptr; }

}  // namespace dfn::io::detail
