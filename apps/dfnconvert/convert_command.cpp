// dfnconvert convert: a mesh from one format to another.
#include "common.h"
#include "commands.h"
#include "dfnkit/io/output_target.h"
#include "vtk_output.h"

namespace dfnconvert {

CLI::App* add_convert_command(CLI::App& app, ConvertCommandLine& cli) {
  auto* convert = app.add_subcommand("convert", "Convert a mesh between .msh 2.2/4.1, .vtu and Exodus II, or to legacy .vtk");
  convert->add_option("IN", cli.in, "Input mesh (.msh 2.2 or 4.1, ASCII or binary; .vtu, uncompressed or zlib; .exo); format detected from its content")
      ->required()
      ->check(CLI::ExistingFile);
  convert->add_option("OUT", cli.out, "Output mesh; - for standard output (.msh 4.1 unless --format)")->required();
  convert->add_option("--format", cli.format,
                      "Output format: msh22, msh41, vtu, exo, vtk (default: from OUT's extension, .msh = msh41)")
      ->check(CLI::IsMember({"msh22", "msh41", "msh", "vtu", "exo", "vtk"}));
  auto* binary_flag = convert->add_flag("--binary", cli.binary, "Binary .msh (default: ASCII .msh; VTU is binary by default)");
  convert->add_flag("--ascii", cli.ascii, "ASCII VTU or .vtk (default: binary: raw appended VTU, big-endian .vtk)")
      ->excludes(binary_flag);
  add_vtu_compression_option(*convert, cli.vtu_compression);
  convert->footer(
      "Examples:\n"
      "  dfnconvert convert examples/coarse.msh coarse.vtu\n"
      "  dfnconvert convert examples/coarse.msh coarse_zlib.vtu --vtu-compression zlib\n"
      "  dfnconvert convert examples/coarse.msh coarse.vtk --ascii\n"
      "  dfnconvert convert examples/coarse.msh coarse_22.msh --format msh22 --binary\n"
      "  dfnconvert convert examples/coarse.msh - --format exo > coarse.exo");
  return convert;
}

int run_convert(const ConvertCommandLine& cli) {
  dfn::io::MeshWriteOptions o;
  if (!cli.format.empty()) o.format = *dfn::io::parse_mesh_format(cli.format);
  else o.format = output_format(cli.out);
  o.binary = cli.binary;
  o.ascii = cli.ascii;
  apply_vtu_compression(cli.vtu_compression, o);
  const dfn::io::Mesh mesh = read_with_progress(cli.in);
  Progress p("writing " + dfn::io::output_name(cli.out));
  o.progress = p.callback();
  dfn::io::write_mesh(mesh, cli.out, o);
  return kOk;
}

}  // namespace dfnconvert
