#pragma once
/// \file atomic_file.h
/// Output files appear whole or not at all: writers write to a temporary file beside the
/// target and rename it over the target only after everything was written and flushed.

#include <fstream>
#include <string>

namespace dfn::io {

/// An output file stream that becomes `path` on commit(); if destroyed without commit()
/// (an exception while writing) the temporary file is removed and `path` is untouched.
class AtomicOutputFile {
 public:
  /// Opens PATH.tmp-XXXX for writing (binary mode). Throws FileError when it cannot.
  explicit AtomicOutputFile(const std::string& path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames onto the target. Throws FileError on any I/O failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace dfn::io
