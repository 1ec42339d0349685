// make_box_msh: writes a generated box (dfn::io::generate_box, numbered as box.h says) to a
// mesh file, for the conversion benchmark (bench/convert_bench.sh) and for seed corpora.
//
//   make_box_msh NX NY NZ OUT [--type hex|tet|prism|pyramid] [--binary] [--ascii]
//                [--no-boundary] [--format msh22|msh41|vtu|exo] [--entity-per-group]
//                [--box X0,Y0,Z0,X1,Y1,Z1]
//
// The box is [0, NX] x [0, NY] x [0, NZ] (integer coordinates, so exact in every format), or
// the one --box gives (the coarse mesh `dfnconvert mesh --box ... --cells NX,NY,NZ` refines,
// for `dfnconvert check --coarse`; bench/berre_fidelity.py uses it).
// The format comes from OUT's extension unless --format is given; --binary writes binary
// .msh, --ascii ASCII VTU. --entity-per-group gives every cell the entity tag of its physical
// group (one volume entity, one per side: what Gmsh writes for a meshed box) instead of the
// generator's entity per coarse cell (box.h), whose million entities make .msh 4.1 a million
// element blocks. Exit codes: 0 written, 1 bad input, 2 usage.

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "dfnkit/io/box.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "make_box_msh: %s\nusage: make_box_msh NX NY NZ OUT [--type hex|tet|prism|pyramid] [--binary] "
               "[--ascii] [--no-boundary] [--format msh22|msh41|vtu|exo] [--entity-per-group] "
               "[--box X0,Y0,Z0,X1,Y1,Z1]\n",
               why);
  return 2;
}

bool parse_count(std::string_view s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && out >= 1;
}

// Six comma-separated numbers, read with strtod as dfnconvert reads --box.
bool parse_box(const char* text, dfn::io::BoxSpec& spec) {
  double v[6];
  const char* p = text;
  for (int k = 0; k < 6; ++k) {
    char* end = nullptr;
    v[k] = std::strtod(p, &end);
    if (end == p || (k < 5 && *end != ',') || (k == 5 && *end != '\0')) return false;
    p = end + 1;
  }
  spec.min = {v[0], v[1], v[2]};
  spec.max = {v[3], v[4], v[5]};
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) return usage("too few arguments");
  dfn::io::BoxSpec spec;
  for (int a = 0; a < 3; ++a)
    if (!parse_count(argv[1 + a], spec.cells[std::size_t(a)])) return usage("NX, NY and NZ must be positive integers");
  const std::string out = argv[4];
  dfn::io::MeshWriteOptions options;
  bool format_given = false, entity_per_group = false, box_given = false;
  try {
    for (int i = 5; i < argc; ++i) {
      const std::string_view arg = argv[i];
      if (arg == "--binary") options.binary = true;
      else if (arg == "--ascii") options.ascii = true;
      else if (arg == "--no-boundary") spec.boundary_faces = false;
      else if (arg == "--entity-per-group") entity_per_group = true;
      else if (arg == "--box" && i + 1 < argc) {
        if (!parse_box(argv[++i], spec)) return usage("--box expects X0,Y0,Z0,X1,Y1,Z1");
        box_given = true;
      } else if (arg == "--type" && i + 1 < argc) spec.type = dfn::io::cell_type_from_box_name(argv[++i]);
      else if (arg == "--format" && i + 1 < argc) {
        const auto f = dfn::io::parse_mesh_format(argv[++i]);
        if (!f) return usage("unknown --format");
        options.format = *f;
        format_given = true;
      } else {
        return usage(("unknown argument " + std::string(arg)).c_str());
      }
    }
    if (!box_given) {
      spec.min = {0, 0, 0};
      spec.max = {double(spec.cells[0]), double(spec.cells[1]), double(spec.cells[2])};
    }
    if (!format_given) options.format = dfn::io::format_from_extension(out);
    dfn::io::Mesh mesh = dfn::io::generate_box(spec);
    if (entity_per_group) mesh.cell_entity = mesh.cell_physical;
    dfn::io::write_mesh(mesh, out, options);
    std::printf("%s: %zu nodes, %zu cells\n", out.c_str(), mesh.node_count(), mesh.cell_count());
  } catch (const dfn::kernel::InputError& e) {
    std::fprintf(stderr, "make_box_msh: %s\n", e.what());
    return 1;
  } catch (const dfn::io::FileError& e) {
    std::fprintf(stderr, "make_box_msh: %s\n", e.what());
    return 1;
  }
  return 0;
}
