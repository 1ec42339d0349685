#include "mapped_file.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace dfn::io::detail {

MappedFile::MappedFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    failure_ = Failure::Open;
    error_ = errno;
    return;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    void* p = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p != MAP_FAILED) {
      map_ = p;
      size_ = std::size_t(st.st_size);
      ::close(fd);
      return;
    }
  }
  read_all(fd);
  ::close(fd);
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : map_(other.map_), size_(other.size_), heap_(std::move(other.heap_)), failure_(other.failure_), error_(other.error_) {
  other.map_ = nullptr;
  other.size_ = 0;
}

MappedFile::~MappedFile() {
  if (map_) ::munmap(map_, size_);
}

void MappedFile::read_all(int fd) {
  std::size_t cap = std::size_t(1) << 20;
  heap_.reset(new char[cap]);
  for (;;) {
    if (size_ == cap) {
      std::unique_ptr<char[]> bigger(new char[2 * cap]);
      std::memcpy(bigger.get(), heap_.get(), size_);
      heap_ = std::move(bigger);
      cap *= 2;
    }
    const ssize_t k = ::read(fd, heap_.get() + size_, cap - size_);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      failure_ = Failure::Read;
      error_ = errno;
      return;
    }
    if (k == 0) return;
    size_ += std::size_t(k);
  }
}

}  // namespace dfn::io::detail
