#include "dfnkit/io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include <unistd.h>

#include "dfnkit/io/parse_error.h"

namespace dfn::io {

AtomicOutputFile::AtomicOutputFile(const std::string& path) : path_(path) {
  std::random_device rd;
  tmp_ = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError(path + ": cannot open for writing: " + std::strerror(errno));
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicOutputFile::commit() {
  out_.flush();
  if (!out_) throw FileError(path_ + ": write failed");
  out_.close();
  if (out_.fail()) throw FileError(path_ + ": close failed");
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw FileError(path_ + ": cannot replace: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace dfn::io
