#pragma once
// The check every mesh writer makes before writing. Private to dfnkit::converters.

#include <string>

#include "dfnkit/io/mesh.h"

namespace dfn::io::detail {

/// Throws InputError("cannot write the mesh as FORMAT: why") unless the mesh's arrays agree
/// in size and its cells refer to existing nodes: otherwise a writer would read out of bounds
/// or write a file that cannot be read back. Cheap (linear, no allocation).
void check_writable(const Mesh& m, const char* format);

/// The same InputError, for a writer's own further checks.
[[noreturn]] void reject_unwritable(const char* format, const std::string& why);

}  // namespace dfn::io::detail
