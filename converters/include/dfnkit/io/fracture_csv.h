#pragma once
/// \file fracture_csv.h
/// PorePy's CSV fracture lists: one fracture per row, its corners flattened
/// x0,y0,z0,x1,y1,z1,...; an optional first row of exactly six numbers is the domain box
/// xmin,ymin,zmin,xmax,ymax,zmax (six numbers cannot be a polygon: that would be two corners).
/// Blank lines and lines starting with '#' are skipped; trailing empty fields (spreadsheet
/// padding) are ignored. Fracture indices are 0-based row numbers, not counting the domain row.

#include <string>
#include <string_view>

#include "dfnkit/io/fracture_list.h"

namespace dfn::io {

/// Parses CSV text; `file` names it in messages. Throws ParseError on bad content.
FractureList parse_fractures_csv(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options = {});

}  // namespace dfn::io
