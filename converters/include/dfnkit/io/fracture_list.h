#pragma once
/// \file fracture_list.h
/// Fracture lists as files give them: the thesis' JSON (fracture_json.h), PorePy's CSV
/// (fracture_csv.h), Gmsh .geo (fracture_geo.h) and dfnWorks' polygon files
/// (fracture_dfnworks.h). Every reader returns the same
/// FractureList, and every fracture in it has been through the kernel's polygon validation
/// (dfn::kernel::FracturePolygon) after its exactly collinear and repeated corners were
/// removed. Bad input throws ParseError: "FILE:LINE: fracture N: what is wrong (value)".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::io {

// The fracture types moved to the mesh model (dfnkit/mesh/fracture_spec.h); these names stay
// for one release.
using dfn::Box;
using dfn::default_material_id;
using dfn::FractureLimit;
using dfn::FractureList;
using dfn::FractureSpec;
using dfn::parse_fracture_limit;
using dfn::Point3;
using dfn::to_string;

/// The formats, chosen by file extension (or by name: parse_fracture_format).
enum class FractureFormat { Json, Csv, Geo, Dfnworks };

/// "json", "csv", "geo" or "dfnworks".
const char* to_string(FractureFormat format);
/// The format named exactly as to_string gives it, else nullopt.
std::optional<FractureFormat> parse_fracture_format(std::string_view name);

/// The limit a fracture of `format` gets when its file gives none: recovered for CSV, .geo
/// and dfnWorks (the polygon as PorePy and Gmsh users mean it: its edges are recovered in the mesh),
/// truncated for the thesis' JSON (the original tool's default; a fracture's "Limit" wins).
FractureLimit default_limit(FractureFormat format);

/// Options of the fracture readers.
struct FractureReadOptions {
  /// Limit of fractures whose file gives none (CSV, .geo, JSON without "Limit"); nullopt:
  /// the format's default, default_limit(format).
  std::optional<FractureLimit> default_limit;
  /// default_limit, else the format's.
  FractureLimit limit_for(FractureFormat format) const;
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
  /// When > 0, a fracture refused as not planar whose corners all lie within this fraction
  /// of its diameter from their best-fit plane (Newell normal through the centroid) is
  /// projected onto that plane, in doubles, and validated again with planarity_tolerance;
  /// FractureList::warnings names it and the largest move.
  double project_to_plane = 0;
  /// JSON: an unknown key is an error (ParseError at its line) instead of a warning.
  bool strict_keys = false;
};

/// The format of a path by its extension (.json, .csv, .geo, .dat for dfnWorks;
/// case-insensitive), or nullopt.
std::optional<FractureFormat> fracture_format_from_path(const std::string& path);

/// Every reader's list gets warnings for fractures projected onto their plane
/// (FractureReadOptions::project_to_plane) and for duplicates: a fracture whose corners are
/// those of an earlier one, in any order (it would mesh as a second group on the same
/// surface). JSON readers also warn about unknown keys (or refuse them, strict_keys).
///
/// Reads a fracture list, choosing the reader by extension. A .json file may be a thesis
/// configuration (its "Fractures"; "Mesh" is not looked for) or the list form
/// {"domain": {"min", "max"}, "fractures": [{"id", "points"}]}.
/// Throws FileError when the file cannot be read, ParseError on bad content.
FractureList read_fractures(const std::string& path, const FractureReadOptions& options = {});
/// Reads a fracture list in `format`, whatever the extension.
FractureList read_fractures(const std::string& path, FractureFormat format, const FractureReadOptions& options = {});

/// Parses fracture-list text already in memory; `file` names it in messages.
FractureList parse_fractures(std::string_view text, FractureFormat format, const std::string& file,
                             const FractureReadOptions& options = {});

}  // namespace dfn::io
