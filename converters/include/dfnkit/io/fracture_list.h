#pragma once
/// \file fracture_list.h
/// Fracture lists as files give them: the thesis' JSON (fracture_json.h), PorePy's CSV
/// (fracture_csv.h) and Gmsh .geo (fracture_geo.h). Every reader returns the same
/// FractureList, and every fracture in it has been through the kernel's polygon validation
/// (dfn::kernel::FracturePolygon) after its exactly collinear and repeated corners were
/// removed. Bad input throws ParseError: "FILE:LINE: fracture N: what is wrong (value)".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/kernel/point.h"

namespace dfn::io {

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

/// The three formats, chosen by file extension.
enum class FractureFormat { Json, Csv, Geo };

/// Options of the fracture readers.
struct FractureReadOptions {
  /// Limit of fractures whose file gives none (CSV, .geo, JSON without "Limit"). The
  /// original tool's default is truncated.
  FractureLimit default_limit = FractureLimit::Truncated;
  /// .geo: an ECMAScript regular expression searched, case-insensitively, in Physical
  /// Surface names; the surfaces of matching groups are the fractures. When no group
  /// matches, every plane surface not lying on a face of the domain box is one.
  std::string geo_fracture_pattern = "FRACTURE";
  /// .geo: a loop corner whose distance to the segment between its neighbours is at most this
  /// times the diagonal of the polygon's bounding box is removed as a split-edge point (inexact
  /// input cleaning, applied before the exact validation; dimensionless; 0 removes
  /// only exactly collinear corners). Gmsh files written by PorePy split fracture edges at
  /// intersection points rounded to doubles, up to about 1e-15 off the edge; genuine corners
  /// of the Berre et al. benchmarks are at least 3e-4 off.
  double geo_split_tolerance = 1e-9;
  /// Largest distance of a corner from the fracture's plane, as a fraction of its diameter
  /// (passed to dfn::kernel::PolygonOptions).
  double planarity_tolerance = 1e-6;
  /// A repeated fracture index is an error (ParseError naming both lines) unless this is
  /// set: then each later repetition gets the smallest index no fracture of the file uses,
  /// and FractureList::warnings says so. (The thesis' fl_case4.json repeats index 1 where
  /// the sequence lacks 39.)
  bool renumber_duplicate_indices = false;
};

/// Material id of fracture `index` when the file gives none: 100 + index (docs/mesher.md, output groups).
int default_material_id(int index);

/// The format of a path by its extension (.json, .csv, .geo; case-insensitive), or nullopt.
std::optional<FractureFormat> fracture_format_from_path(const std::string& path);

/// Reads a fracture list, choosing the reader by extension. A .json file may be a thesis
/// configuration (its "Fractures"; "Mesh" is not looked for) or the list form
/// {"domain": {"min", "max"}, "fractures": [{"id", "points"}]}.
/// Throws FileError when the file cannot be read, ParseError on bad content.
FractureList read_fractures(const std::string& path, const FractureReadOptions& options = {});

/// Parses fracture-list text already in memory; `file` names it in messages.
FractureList parse_fractures(std::string_view text, FractureFormat format, const std::string& file,
                             const FractureReadOptions& options = {});

}  // namespace dfn::io
