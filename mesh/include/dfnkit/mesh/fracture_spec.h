#pragma once
/// \file fracture_spec.h
/// Fractures as the model holds them: index, limit (thesis 3.4), material, corners, where
/// they were defined, and the validated polygon, which travels with the fracture from the
/// reader to the mesher and is never built again. The readers (dfnkit/io/fracture_list.h)
/// fill these; the mesher and the checks take them.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"

namespace dfn {

using dfn::kernel::Point3;

/// How the mesher treats a fracture's boundary (thesis 3.4). The JSON spells them
/// "Erecovered", "Eextended", "Etruncated".
enum class FractureLimit {
  Recovered,  ///< the polygon's edges are recovered in the mesh
  Extended,   ///< the fracture is extended to the faces of the coarse elements its edges cross
  Truncated,  ///< the fracture surface stops where the coarse elements' faces cut it
};

/// "recovered", "extended" or "truncated".
const char* to_string(FractureLimit limit);

/// Parses a limit name, case-insensitively, with or without the leading E of the thesis'
/// spelling ("Erecovered", "recovered", "ETRUNCATED", ...). nullopt for anything else.
std::optional<FractureLimit> parse_fracture_limit(std::string_view text);

/// An axis-aligned box; min < max on every axis when it comes from a reader.
struct Box {
  Point3 min;
  Point3 max;
  friend bool operator==(const Box&, const Box&) = default;
};

/// Largest fracture index a list may use.
inline constexpr int kMaxFractureIndex = 999999999;

/// One fracture as read: its index, boundary treatment, material and corners, and where it
/// was defined (for messages further down the pipeline).
struct FractureSpec {
  /// The user's fracture index (JSON "Index"/"id"; CSV row; .geo FRACTURE_<i> or order).
  /// Unique within a list, from 0 to 999999999.
  int index = 0;
  FractureLimit limit = FractureLimit::Truncated;
  /// Physical tag of the fracture's surface; default_material_id(index) when the file gives
  /// none.
  int material_id = 100;
  /// The corners in order, after removing collinear and repeated corners; they passed
  /// dfn::kernel::FracturePolygon's validation (at least 3, finite, planar, convex).
  std::vector<Point3> corners;
  /// The file it came from and the 1-based line where it starts.
  std::string file;
  int line = 0;
  /// The polygon the reader validated `corners` into, with the user's planarity tolerance;
  /// null when the spec was made by hand (validated_polygon then validates it).
  std::shared_ptr<const kernel::FracturePolygon> polygon;
};

/// The fractures of a file and, when the file says, the domain.
struct FractureList {
  /// In file order.
  std::vector<FractureSpec> fractures;
  /// The domain box: the CSV's first row, the JSON's "domain" or PZGenGrid box, or the
  /// box whose six faces a .geo covers with plane surfaces. nullopt when not given.
  std::optional<Box> domain;
  /// What the reader changed in the input (renumbered duplicate indices), one line each.
  std::vector<std::string> warnings;
};

/// Material id of fracture `index` when the file gives none: 100 + index (docs/mesher.md, output groups).
int default_material_id(int index);

/// The fracture's validated polygon: `spec.polygon` when a reader set it, else the corners
/// validated with the kernel's default options (throws kernel::PolygonError).
kernel::FracturePolygon validated_polygon(const FractureSpec& spec);

}  // namespace dfn
