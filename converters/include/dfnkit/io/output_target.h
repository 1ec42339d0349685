#pragma once
/// \file output_target.h
/// What an output path names: "-" is standard output; a symbolic link is followed to the
/// file it names (the link stays a link); an existing file that is not a regular file (a
/// character device such as /dev/null, a FIFO, a socket) is written in place, never replaced.

#include <string>

namespace dfn::io {

enum class OutputKind {
  File,     ///< a regular file, or nothing yet: written beside it and renamed onto it
  Stdout,   ///< "-": standard output
  Special,  ///< an existing non-regular file: opened and written directly
};

struct OutputTarget {
  std::string path;  ///< the file to write: symbolic links resolved; "-" for Stdout
  OutputKind kind = OutputKind::File;
};

/// Resolves `path` (at most 40 links, as Linux). Throws FileError naming `path` for a link
/// loop or a directory.
OutputTarget resolve_output(const std::string& path);

/// "standard output" for "-", else the path: for messages.
std::string output_name(const std::string& path);

}  // namespace dfn::io
