// libFuzzer target for the .vtu reader (converters/src/vtu_read.cpp).
//
// Bytes are a .vtu file. Accepted outcomes: a ParseError or another dfn::kernel::InputError
// (bad input is rejected with a message), or a mesh. Findings: any other exception (an
// AssertionError from DFN_ASSERT, std::bad_alloc from a size not checked before allocating,
// anything else), a crash or sanitizer report, a mesh that fails Mesh::is_valid(), and a mesh
// that does not survive writing in each encoding (raw appended, base64, ASCII; the binary
// ones also zlib-compressed) and reading back unchanged. Seeds: fuzz/corpus/vtu (the test
// files of tests/data/vtu, small files of each encoding, compressed files of dfnkit, meshio
// and VTK's writer, and compressed files with corrupt headers).

#include <cstdint>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <string_view>

#include "dfnkit/io/mesh.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/vtu.h"
#include "dfnkit/kernel/error.h"

namespace {

using namespace dfn::io;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\n==== vtu_fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

const char* name_of(VtuEncoding e, VtuCompression c) {
  if (c == VtuCompression::Zlib) return e == VtuEncoding::AppendedRaw ? "zlib raw" : "zlib base64";
  return e == VtuEncoding::AppendedRaw ? "raw" : (e == VtuEncoding::Base64 ? "base64" : "ascii");
}

struct Way {
  VtuEncoding encoding;
  VtuCompression compression;
};
constexpr Way kWays[] = {{VtuEncoding::AppendedRaw, VtuCompression::None}, {VtuEncoding::Base64, VtuCompression::None},
                         {VtuEncoding::Ascii, VtuCompression::None},       {VtuEncoding::AppendedRaw, VtuCompression::Zlib},
                         {VtuEncoding::Base64, VtuCompression::Zlib}};

void run(std::string_view input) {
  Mesh mesh;
  try {
    mesh = read_vtu_buffer(input, "fuzz.vtu");
  } catch (const dfn::kernel::InputError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.vtu", 0) != 0) fail("an input error that does not name the file: " + what);
    return;
  }
  std::string why;
  if (!mesh.is_valid(&why)) fail("read_vtu_buffer returned an invalid mesh: " + why);
  for (const Way& way : kWays) {
    const char* name = name_of(way.encoding, way.compression);
    std::ostringstream out;
    VtuWriteOptions opt;
    opt.encoding = way.encoding;
    opt.compression = way.compression;
    try {
      write_vtu(mesh, out, opt);
    } catch (const std::exception& e) {
      fail(std::string("writing a mesh that was read (") + name + ") threw: " + e.what());
    }
    Mesh back;
    try {
      back = read_vtu_buffer(out.str(), "roundtrip.vtu");
    } catch (const std::exception& e) {
      fail(std::string("reading back what we wrote (") + name + ") threw: " + e.what());
    }
    if (!(back == mesh)) fail(std::string("the ") + name + " round trip changed the mesh");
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
