#include "dfnkit/io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>

#include <fcntl.h>
#include <unistd.h>

#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/temporary_files.h"

namespace dfn::io {

namespace {

std::string temporary_name(const std::string& target) {
  std::random_device rd;
  return target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}

// The folder of a file path ("." for a bare name).
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string temporary_directory() {
  const char* d = std::getenv("TMPDIR");
  return d && *d ? d : "/tmp";
}

void flush_standard_output() {
  std::cout.flush();
  if (!std::cout) throw FileError("standard output: write failed");
}

}  // namespace

void test_hold_before_commit(const std::string& tmp) {
  const char* hold = std::getenv("DFNKIT_TEST_HOLD_OUTPUT");
  if (!hold) return;
  std::fprintf(stderr, "holding %s\n", tmp.c_str());
  std::fflush(stderr);
  ::sleep(unsigned(std::atoi(hold)));
}

AtomicOutputFile::AtomicOutputFile(const std::string& path) : path_(path), target_(resolve_output(path)) {
  if (target_.kind == OutputKind::Stdout) {
    stream_ = &std::cout;
    return;
  }
  if (target_.kind == OutputKind::Special) {
    file_.open(target_.path, std::ios::binary);
  } else {
    tmp_ = temporary_name(target_.path);
    registration_ = register_temporary(tmp_);
    file_.open(tmp_, std::ios::binary | std::ios::trunc);
  }
  if (!file_) {
    const int err = errno;
    unregister_temporary(registration_);
    throw FileError(path + ": cannot open for writing: " + std::strerror(err));
  }
  stream_ = &file_;
}

AtomicOutputFile::~AtomicOutputFile() {
  if (committed_ || tmp_.empty()) return;
  file_.close();
  std::remove(tmp_.c_str());
  unregister_temporary(registration_);
}

void AtomicOutputFile::commit() {
  if (target_.kind == OutputKind::Stdout) {
    flush_standard_output();
    committed_ = true;
    return;
  }
  file_.flush();
  if (!file_) throw FileError(path_ + ": write failed");
  file_.close();
  if (file_.fail()) throw FileError(path_ + ": close failed");
  if (target_.kind == OutputKind::File) {
    test_hold_before_commit(tmp_);
    if (std::rename(tmp_.c_str(), target_.path.c_str()) != 0)
      throw FileError(path_ + ": cannot replace: " + std::strerror(errno));
    unregister_temporary(registration_);
  }
  committed_ = true;
}

StagedOutput::StagedOutput(const std::string& path, bool needs_file)
    : path_(path), target_(resolve_output(path)), needs_file_(needs_file) {
  if (target_.kind != OutputKind::File && !needs_file) {
    write_path_ = target_.path;
    return;
  }
  // The folder the temporary will be made in must exist and be writable: checked now, so
  // that a run fails before its work; the temporary itself is made by write_path(), so that a
  // run killed while working (SIGKILL, out of memory) leaves nothing behind.
  const bool beside = target_.kind == OutputKind::File;
  const std::string dir = beside ? folder_of(target_.path) : temporary_directory();
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw FileError(output_name(path) + ": cannot write " +
                    (beside ? std::string("into its directory") : "a temporary file in " + dir) + ": " +
                    std::strerror(errno));
}

const std::string& StagedOutput::write_path() {
  if (!write_path_.empty()) return write_path_;
  const bool beside = target_.kind == OutputKind::File;
  const std::string tmp = temporary_name(beside ? target_.path : temporary_directory() + "/dfnkit-output");
  registration_ = register_temporary(tmp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    unregister_temporary(registration_);
    throw FileError(output_name(path_) + ": cannot create " + tmp + ": " + std::strerror(err));
  }
  ::close(fd);
  write_path_ = tmp;
  staged_ = true;
  return write_path_;
}

StagedOutput::~StagedOutput() {
  if (!staged_) return;
  std::remove(write_path_.c_str());
  unregister_temporary(registration_);
}

void StagedOutput::commit() {
  if (!staged_) {
    if (target_.kind == OutputKind::Stdout) flush_standard_output();
    if (target_.kind == OutputKind::File || needs_file_)
      throw FileError(output_name(path_) + ": nothing was written to it");  // a caller's bug, said plainly
    return;
  }
  if (target_.kind == OutputKind::File) {
    test_hold_before_commit(write_path_);
    if (std::rename(write_path_.c_str(), target_.path.c_str()) != 0)
      throw FileError(path_ + ": cannot replace: " + std::strerror(errno));
  } else {  // a writer that needed a file, for "-" or a device: copy it there
    std::ifstream in(write_path_, std::ios::binary);
    AtomicOutputFile out(path_);
    out.stream() << in.rdbuf();
    out.commit();
    std::remove(write_path_.c_str());
  }
  unregister_temporary(registration_);
  staged_ = false;
}

}  // namespace dfn::io
