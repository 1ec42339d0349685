#pragma once
/// \file fracture_write.h
/// Fracture-list writers, the readers' counterparts (fracture_csv.h, fracture_json.h).
/// Coordinates are written as shortest round-trip decimals, so reading a written list gives
/// back the same doubles: the same fractures, indices, and (JSON) limits and material ids.
///
/// CSV (PorePy): the domain row when the list has a domain, then one row per fracture
/// (x0,y0,z0,x1,...). Indices, limits and materials are not kept (the CSV reader numbers rows
/// from 0, so a list indexed 0, 1, ... in order comes back with the same indices).
///
/// JSON: the thesis form {"PZGenGrid"?, "TolDist"?, "TolAngle"?, "Fractures": [{"Index",
/// "Limit", "MaterialID", "Nodes"}]}. The domain is kept only through a PZGenGrid (the thesis
/// form has no other place for it): give `grid` to make the file a complete `dfnconvert mesh`
/// configuration.

#include <optional>
#include <string>

#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"

namespace dfn::io {

/// Options of the JSON writer.
struct FractureJsonWriteOptions {
  /// Written as "PZGenGrid" (its box is the coarse mesh; usually the list's domain).
  std::optional<GridSpec> grid;
  std::optional<double> tol_dist;
  std::optional<double> tol_angle;
};

/// The CSV text of a list.
std::string format_fractures_csv(const FractureList& list);
/// The thesis-form JSON text of a list.
std::string format_fractures_json(const FractureList& list, const FractureJsonWriteOptions& options = {});

/// Writes the list in the format of the path's extension (.csv or .json; .geo is not
/// written), atomically (atomic_file.h). Throws FileError when it cannot write, InputError for
/// another extension.
void write_fractures(const FractureList& list, const std::string& path,
                     const FractureJsonWriteOptions& json_options = {});

}  // namespace dfn::io
