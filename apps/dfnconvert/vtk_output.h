#pragma once
// dfnconvert's VTK output options, shared by mesh and convert: --vtu-compression.

#include <string>

#include <CLI/CLI.hpp>

#include "dfnkit/io/mesh_io.h"

namespace dfnconvert {

/// Declares --vtu-compression (none or zlib; empty when not given) on `command`.
CLI::Option* add_vtu_compression_option(CLI::App& command, std::string& value);

/// Puts the --vtu-compression value into the write options, whose format is already chosen:
/// it applies to binary .vtu only, and naming it for another output is a usage error
/// (CLI::ValidationError) rather than an option silently ignored.
void apply_vtu_compression(const std::string& value, dfn::io::MeshWriteOptions& options);

}  // namespace dfnconvert
