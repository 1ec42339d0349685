#pragma once
/// \file fracture_geo.h
/// The Gmsh .geo subset people write fracture networks in: variables and arithmetic
/// (+ - * / % ^, comparisons, ?:, Pi, Sqrt, Sin, ... Atan2, Fabs, Exp, Log, Min, Max, ...),
/// newp / newl / newc / news / newll / newcl / newsl / newv / newreg, Point, Line, Curve Loop /
/// Line Loop, Plane Surface, Surface Loop, Volume, Physical Point / Line / Curve / Surface /
/// Volume, `... In Surface` / `... In Volume`, and mesh-only statements (options such as
/// Mesh.X = ..., Transfinite, Recombine, Characteristic Length, MeshSize, Field, ...), which
/// are ignored. Any other statement is a ParseError naming its line.
///
/// The fractures are the plane surfaces of the Physical Surface groups whose name matches
/// FractureReadOptions::geo_fracture_pattern; when no group matches, every plane surface not
/// lying on a face of the domain box (or, without one, of the bounding box of all points).
/// Their index is the number ending the
/// group name when each such group holds one surface (FRACTURE_<i>), else their order. A
/// fracture's corners are the start points of its loop's oriented lines, with split-edge
/// points removed (see FractureReadOptions::geo_split_tolerance). Lines of a loop may be listed
/// out of order: they are chained as Gmsh does (orientations kept). The domain box is the box
/// between the outermost axis-aligned plane surfaces, when plane surfaces cover its six faces.

#include <string>
#include <string_view>

#include "dfnkit/io/fracture_list.h"

namespace dfn::io {

/// Parses .geo text; `file` names it in messages. Throws ParseError on bad content (and
/// dfn::kernel::InputError for an invalid geo_fracture_pattern).
FractureList parse_fractures_geo(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options = {});

}  // namespace dfn::io
