#include "dfnkit/io/output_target.h"

#include <filesystem>
#include <system_error>

#include "dfnkit/io/parse_error.h"

namespace dfn::io {

namespace fs = std::filesystem;

OutputTarget resolve_output(const std::string& path) {
  if (path == "-") return {"-", OutputKind::Stdout};
  // What the path finally names, through every link: a device, FIFO or socket is written
  // where it is, by its own name (/dev/stdout -> /proc/self/fd/1 -> "pipe:[...]" cannot be
  // followed by reading the links, only by opening them).
  std::error_code ec0;
  const fs::file_status final_status = fs::status(path, ec0);
  if (!ec0 && fs::exists(final_status) && !fs::is_regular_file(final_status) && !fs::is_directory(final_status))
    return {path, OutputKind::Special};
  fs::path p = path;
  constexpr int kMaxLinks = 40;  // Linux's own bound (ELOOP)
  for (int links = 0;; ++links) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    // Nothing there (or nothing we may look at): a new file, whose opening reports any error.
    if (ec || st.type() == fs::file_type::not_found) return {p.string(), OutputKind::File};
    if (st.type() == fs::file_type::regular) return {p.string(), OutputKind::File};
    if (st.type() == fs::file_type::directory) throw FileError(path + ": is a directory");
    if (st.type() != fs::file_type::symlink) return {p.string(), OutputKind::Special};
    if (links == kMaxLinks) throw FileError(path + ": too many levels of symbolic links");
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw FileError(path + ": cannot read the symbolic link: " + ec.message());
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
}

std::string output_name(const std::string& path) { return path == "-" ? "standard output" : path; }

}  // namespace dfn::io
