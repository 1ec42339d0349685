#pragma once
// The readers' input layer (.msh, .vtu, fracture lists): a whole file in memory, parsed in
// place. Private to dfnkit::converters.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace dfn::io::detail {

/// Mapped when it is a regular file (no copy; MAP_POPULATE maps it in one go instead of one
/// page fault per page), else (pipes, special or empty files, a failed mapping) read to its
/// end in large blocks. Throws nothing: each reader words its own messages from failure().
class MappedFile {
 public:
  enum class Failure { None, Open, Read };

  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  MappedFile& operator=(MappedFile&&) = delete;

  /// Which step failed, and its errno.
  Failure failure() const { return failure_; }
  int error() const { return error_; }

  std::string_view view() const {
    return {map_ ? static_cast<const char*>(map_) : heap_.get(), size_};
  }

 private:
  void read_all(int fd);

  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::unique_ptr<char[]> heap_;
  Failure failure_ = Failure::None;
  int error_ = 0;
};

}  // namespace dfn::io::detail
