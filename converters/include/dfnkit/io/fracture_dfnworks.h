#pragma once
/// \file fracture_dfnworks.h
/// dfnWorks' polygon files: the `polygons.dat` that dfnGen writes for every network it
/// generates, and that its `add_user_fract_from_file(shape="poly", ...)` reads back
/// (e.g. dfnWorks' examples/user_polygons/polygons.dat). The layout:
///
///     nPolygons: N
///     k {x1, y1, z1} {x2, y2, z2} ... {xk, yk, zk}
///     ... (N lines, one polygon each)
///
/// Blank lines and `//` comments (to the end of a line) are skipped; spaces around the
/// numbers, braces and commas are free. Fracture indices are 1-based in file order, as
/// dfnWorks numbers its fractures, so group fracture_1 is dfnWorks' fracture 1. dfnWorks
/// files carry no domain: give the box (`dfnconvert mesh --box`; dfnWorks' domain of size
/// (Lx, Ly, Lz) is centred on the origin, from -L/2 to L/2).

#include <string>
#include <string_view>

#include "dfnkit/io/fracture_list.h"

namespace dfn::io {

/// Parses a dfnWorks polygon file's text; `file` names it in messages. Throws ParseError
/// ("FILE:LINE: what") on bad content: a missing or bad `nPolygons:` header, a vertex count
/// that is not an integer of at least 3 or that the line's vertices do not match, a vertex
/// that is not `{x, y, z}`, fewer or more polygon lines than the header says, and every
/// polygon the kernel's validation refuses.
FractureList parse_fractures_dfnworks(std::string_view text, const std::string& file,
                                      const FractureReadOptions& options = {});

}  // namespace dfn::io
