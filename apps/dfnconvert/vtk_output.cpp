// dfnconvert's VTK output options (vtk_output.h).
#include "vtk_output.h"

namespace dfnconvert {

CLI::Option* add_vtu_compression_option(CLI::App& command, std::string& value) {
  return command
      .add_option("--vtu-compression", value,
                  "Compression of binary .vtu data: none (default: the fastest) or zlib (6 to 8 times smaller, "
                  "3.5 to 5 times slower to write; "
                  "vtkZLibDataCompressor, as ParaView and meshio write by default)")
      ->check(CLI::IsMember({"none", "zlib"}));
}

void apply_vtu_compression(const std::string& value, dfn::io::MeshWriteOptions& options) {
  if (value.empty()) return;
  if (options.format != dfn::io::MeshFormat::Vtu)
    throw CLI::ValidationError("--vtu-compression", "applies to .vtu output only (the output is " +
                                                        std::string(dfn::io::to_string(options.format)) + ")");
  if (options.ascii && value == "zlib")
    throw CLI::ValidationError("--vtu-compression", "zlib applies to binary .vtu, not to --ascii");
  options.vtu_compression = value == "zlib" ? dfn::io::VtuCompression::Zlib : dfn::io::VtuCompression::None;
}

}  // namespace dfnconvert
