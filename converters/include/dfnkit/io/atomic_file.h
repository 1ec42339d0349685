#pragma once
/// \file atomic_file.h
/// Output files appear whole or not at all: writers write to a temporary file beside the
/// target and rename it over the target only after everything was written and flushed.
/// Targets are resolved by resolve_output (output_target.h): a symbolic link is written
/// through, standard output ("-") and devices or FIFOs are written directly (they cannot be
/// replaced, so a failure there can leave part of the output written). Temporaries are
/// registered for removal on signals (temporary_files.h).

#include <fstream>
#include <memory>
#include <string>

#include "dfnkit/io/output_target.h"

namespace dfn::io {

/// An output file stream that becomes `path` on commit(); if destroyed without commit()
/// (an exception while writing) the temporary file is removed and `path` is untouched.
class AtomicOutputFile {
 public:
  /// Opens TARGET.tmp-PID-N for writing (binary mode), or the target itself when it is "-"
  /// or not a regular file. Throws FileError when it cannot.
  explicit AtomicOutputFile(const std::string& path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return *stream_; }
  /// Flushes, closes and renames onto the target. Throws FileError on any I/O failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  OutputTarget target_;
  std::ofstream file_;
  std::ostream* stream_ = nullptr;
  int registration_ = -1;
  bool committed_ = false;
};

/// One of several outputs that must appear together or not at all (a mesh and its --stats):
/// construct every one first (the folder each temporary will be made in is checked, so a
/// missing or read-only directory fails before any work), write each to write_path() (which
/// creates the temporary, empty, beside the target), then commit() each. Destroyed without
/// commit(), the temporary is removed and the target untouched.
class StagedOutput {
 public:
  /// `needs_file`: the writer needs a real, seekable file (netCDF); for "-" and special
  /// targets the output is then staged in $TMPDIR and copied to the target on commit().
  explicit StagedOutput(const std::string& path, bool needs_file = false);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// Where the writer writes: the temporary (created by the first call; FileError when it
  /// cannot be), or the target itself ("-", a device, a FIFO).
  const std::string& write_path();
  const OutputTarget& target() const { return target_; }
  /// Renames the temporary onto the target (or copies it there). Throws FileError.
  void commit();

 private:
  std::string path_, write_path_;
  OutputTarget target_;
  bool needs_file_ = false;
  bool staged_ = false;  // write_path_ is our temporary
  int registration_ = -1;
};

/// Test hook, not a feature: when DFNKIT_TEST_HOLD_OUTPUT=SECONDS is set, every commit of
/// a temporary first prints "holding TEMPORARY" on stderr and sleeps that long, so that a
/// test can signal the process while the temporary exists.
void test_hold_before_commit(const std::string& tmp);

}  // namespace dfn::io
