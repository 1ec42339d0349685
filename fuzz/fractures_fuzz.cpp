// fractures_fuzz: libFuzzer target for the fracture-list readers (dfn::io: CSV, JSON, .geo,
// dfnWorks polygons).
//
// Input: the first byte chooses the reader: with bit 3 set, dfnWorks' polygon files; else its
// value modulo 4: 0 CSV, 1 JSON fracture list, 2 .geo, 3 whole thesis configuration. Bit 2
// of that byte turns the .geo split-edge tolerance off (exact cleaning only). The remaining
// bytes are the file's text. Seed files in fuzz/corpus/fractures start with the ASCII digit
// '0'..'3' (or '4'..'7'), or '8' for dfnWorks, so they are readable.
//
// A reader may accept the text or reject it with a dfn::kernel::InputError whose message is
// one line. Anything else is a finding, and so is an accepted list that breaks the readers'
// contract: fewer than three corners, a polygon the kernel now rejects, a duplicate index,
// or an index or material outside their ranges. A finding prints the reader, the message and
// the input, then traps.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <set>
#include <string>
#include <string_view>

#include "dfnkit/io/fracture_csv.h"
#include "dfnkit/io/fracture_dfnworks.h"
#include "dfnkit/io/fracture_geo.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"

namespace {

const char* const kReaders[] = {"csv", "json", "geo", "config", "dfnworks"};

[[noreturn]] void finding(int mode, std::string_view text, const std::string& what) {
  std::fprintf(stderr,
               "\n==== fractures_fuzz (%s reader): %s\n---- input (%zu bytes):\n%.*s\n----\n",
               kReaders[mode], what.c_str(), text.size(), int(text.size()), text.data());
  __builtin_trap();
}

void check(int mode, std::string_view text, const dfn::io::FractureList& list) {
  std::set<int> indices;
  for (const dfn::io::FractureSpec& f : list.fractures) {
    if (f.corners.size() < 3) finding(mode, text, "accepted a fracture with fewer than 3 corners");
    if (!indices.insert(f.index).second) finding(mode, text, "accepted a duplicate index");
    if (f.index < 0 || f.index > 999999999) finding(mode, text, "index out of range");
    if (f.material_id < 1) finding(mode, text, "material id below 1");
    if (f.line < 1) finding(mode, text, "fracture without a line");
    try {
      const dfn::kernel::FracturePolygon again(f.corners);
      (void)again;
    } catch (const dfn::kernel::PolygonError& e) {
      finding(mode, text, std::string("accepted corners the kernel rejects: ") + e.what());
    }
  }
  if (list.domain)
    for (int axis = 0; axis < 3; ++axis)
      if (!(list.domain->min[axis] < list.domain->max[axis]))
        finding(mode, text, "empty domain box");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = (data[0] & 8) ? 4 : data[0] % 4;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  dfn::io::FractureReadOptions options;
  if (data[0] & 4) options.geo_split_tolerance = 0;
  try {
    switch (mode) {
      case 0:
        check(mode, text, dfn::io::parse_fractures_csv(text, "fuzz.csv", options));
        break;
      case 1:
        check(mode, text, dfn::io::parse_fractures_json(text, "fuzz.json", options));
        break;
      case 2:
        check(mode, text, dfn::io::parse_fractures_geo(text, "fuzz.geo", options));
        break;
      case 4:
        check(mode, text, dfn::io::parse_fractures_dfnworks(text, "fuzz.dat", options));
        break;
      default: {
        dfn::io::DfnConfigOptions config;
        config.require_mesh_file = false;  // the verdict must not depend on the file system
        config.fractures = options;
        const dfn::io::DfnConfig c = dfn::io::parse_dfn_config(text, "fuzz/config.json", config);
        check(mode, text, c.fractures);
        if (c.grid && c.fractures.domain && !(c.grid->box == *c.fractures.domain))
          finding(mode, text, "domain is not the grid box");
        break;
      }
    }
  } catch (const dfn::kernel::InputError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos)
      finding(mode, text, "InputError message is not one line: " + what);
  } catch (const dfn::kernel::AssertionError& e) {
    finding(mode, text, std::string("AssertionError: ") + e.what());
  } catch (const std::exception& e) {
    finding(mode, text, std::string("exception that is not an InputError: ") + e.what());
  } catch (...) {
    finding(mode, text, "non-standard exception");
  }
  return 0;
}
