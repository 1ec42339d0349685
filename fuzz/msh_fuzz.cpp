// libFuzzer target for the Gmsh .msh reader and writer (converters/src/msh_read.cpp and
// msh_write.cpp).
//
// Bytes are a .msh file (2.2 or 4.1, ASCII or binary). Accepted outcomes: a ParseError or
// another dfn::kernel::InputError that names the file, or a mesh. Findings: any other
// exception (an AssertionError from DFN_ASSERT, std::bad_alloc from a count not checked
// before allocating, anything else), a crash or sanitizer report, a mesh that fails
// Mesh::is_valid(), and a mesh that does not survive writing and reading back unchanged:
// in 2.2 (ASCII and binary) whenever its tags fit the format, and in 4.1 (ASCII and binary)
// whenever each (dimension, entity) carries one physical tag (otherwise 4.1 must keep
// everything but the entity tags of the cells it separates). A writer may refuse a mesh the
// format cannot hold (an InputError: tags beyond an int); nothing else.
// Seeds: fuzz/corpus/msh (small files Gmsh, meshio and dfnkit write, in every flavour, the
// benchmark's fl_case4 coarse mesh, and broken files from tests/test_msh.cpp).

#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/msh.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

namespace {

using namespace dfn::io;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\n==== msh_fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

// True when every (cell dimension, entity tag) carries a single physical tag: what 4.1 can
// store without separating entities.
bool entities_consistent(const Mesh& m) {
  std::map<std::pair<int, int>, int> physical;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const auto key = std::make_pair(cell_dimension(m.cell_types[c]), m.cell_entity[c]);
    if (physical.try_emplace(key, m.cell_physical[c]).first->second != m.cell_physical[c]) return false;
  }
  return true;
}

void run(std::string_view input) {
  Mesh mesh;
  try {
    mesh = read_msh_buffer(input, "fuzz.msh");
  } catch (const dfn::kernel::InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.msh:", 0) != 0) fail("an input error that does not name the file and place: " + what);
    return;
  }
  std::string why;
  if (!mesh.is_valid(&why)) fail("read_msh_buffer returned an invalid mesh: " + why);
  const bool consistent = entities_consistent(mesh);
  for (MshVersion version : {MshVersion::V22, MshVersion::V41})
    for (bool binary : {false, true}) {
      const std::string flavour = std::string(version == MshVersion::V22 ? "2.2" : "4.1") + (binary ? " binary" : " ASCII");
      MshWriteOptions options;
      options.version = version;
      options.binary = binary;
      std::string bytes;
      try {
        bytes = write_msh_buffer(mesh, options);
      } catch (const dfn::kernel::InputError&) {
        continue;  // a mesh this format cannot hold (e.g. tags beyond an int)
      } catch (const std::exception& e) {
        fail("writing " + flavour + " threw: " + e.what());
      }
      Mesh back;
      try {
        back = read_msh_buffer(bytes, "roundtrip.msh");
      } catch (const std::exception& e) {
        fail("reading back what we wrote in " + flavour + " threw: " + e.what());
      }
      if (version == MshVersion::V41 && !consistent) {
        if (back.cell_physical != mesh.cell_physical) fail("4.1 changed physical tags");
        back.cell_entity = mesh.cell_entity;  // separated entities get new tags, by design
      }
      if (!(back == mesh)) fail("the " + flavour + " round trip changed the mesh");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const dfn::kernel::AssertionError& e) {
    fail(std::string("AssertionError: ") + e.what());
  } catch (const dfn::kernel::Error& e) {
    fail(std::string("unexpected dfnkit exception (not an InputError): ") + e.what());
  } catch (const std::exception& e) {
    fail(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
