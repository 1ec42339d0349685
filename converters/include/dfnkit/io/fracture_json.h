#pragma once
/// \file fracture_json.h
/// The thesis' JSON input (Appendix A; the original tool's dfn_schema.json): a coarse mesh
/// (PZGenGrid box or a .msh path), tolerances and the fractures. `//` and `/* */` comments and
/// unknown keys are accepted, as the original tool's files contain them; the unknown keys are
/// listed so that a caller can say they were ignored.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// A box grid to generate (the JSON's "PZGenGrid").
struct GridSpec {
  /// "minX" / "x0" / "Origin" (default 0, 0, 0) to "maxX" / "xf" / "Endpoint", or origin +
  /// "Dimensions".
  Box box;
  /// "Nels" / "nelDiv": cells along x, y, z, each at least 1.
  std::array<int, 3> cells{1, 1, 1};
  /// "MMeshType": EHexahedral, ETetrahedral, EPrismatic or EPyramidal (Hexahedron,
  /// Tetrahedron, Prism, Pyramid).
  CellType cell_type = CellType::Hexahedron;
  /// 1-based line of "PZGenGrid" in the file.
  int line = 0;
};

/// A whole thesis configuration file.
struct DfnConfig {
  /// The file read.
  std::string path;
  /// The generated coarse grid, when the file has "PZGenGrid".
  std::optional<GridSpec> grid;
  /// The coarse mesh path as written in "Mesh"; empty when absent.
  std::string mesh_as_written;
  /// The coarse mesh path as resolved (see read_dfn_config); empty when "Mesh" is absent.
  std::string mesh;
  /// 1-based line of "Mesh" (0 when absent).
  int mesh_line = 0;
  /// "TolDist" (length, >= 0); nullopt when absent (the original tool then uses
  /// dfn::kDefaultTolDist, dfnkit/mesh/tolerances.h).
  std::optional<double> tol_dist;
  /// "TolAngle" (radians, in [0, pi/2]); nullopt when absent (the original tool:
  /// dfn::kDefaultTolAngle).
  std::optional<double> tol_angle;
  /// "PreRefine": uniform refinements of the coarse mesh before fracture insertion.
  int pre_refine = 0;
  /// The fractures; `domain` is the PZGenGrid box (or the list form's "domain").
  FractureList fractures;
  /// Keys that were accepted and ignored, in file order, each once: top-level keys as they
  /// are ("Domains"), others with their parent ("PZGenGrid.Foo", "Fractures[].K").
  std::vector<std::string> ignored_keys;
};

/// Options of read_dfn_config.
struct DfnConfigOptions {
  /// When true, a "Mesh" that cannot be found is a ParseError. When false (a caller that
  /// overrides the coarse mesh), `mesh` is then the path joined to the file's folder.
  bool require_mesh_file = true;
  /// Passed to the fracture validation (planarity tolerance, default limit).
  FractureReadOptions fractures;
};

/// Reads a thesis configuration. "Mesh" is resolved relative to the JSON file's folder,
/// then relative to each parent folder in turn (the original tool ran from its repository
/// root, so its files name meshes relative to that), and absolute paths are kept.
/// A file with both "PZGenGrid" and "Mesh" is an error; one with neither is accepted (the
/// caller must then supply the coarse mesh). Throws FileError when the file cannot be read and
/// ParseError ("FILE:LINE: ...") on bad content.
DfnConfig read_dfn_config(const std::string& path, const DfnConfigOptions& options = {});

/// Parses configuration text in memory; `path` names the file in messages and anchors the
/// "Mesh" search.
DfnConfig parse_dfn_config(std::string_view text, const std::string& path,
                           const DfnConfigOptions& options = {});

/// The fractures of JSON text: a configuration's "Fractures" (with the PZGenGrid box as domain)
/// or the list form {"domain": {"min", "max"}, "fractures": [{"id", "points"}]}.
FractureList parse_fractures_json(std::string_view text, const std::string& file,
                                  const FractureReadOptions& options = {});

}  // namespace dfn::io
