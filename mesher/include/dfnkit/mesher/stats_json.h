#pragma once
/// \file stats_json.h
/// The stats of build_two_scale_mesh as a JSON object (nlohmann::ordered_json: the keys stay
/// in the order written), which `dfnconvert mesh --stats FILE.json` completes with its read
/// and write times and writes. Sections: "seconds" (per step), "coarse" (SkeletonReport),
/// "polyhedra" (VolumeReport), "counts" (OutputReport), "quality" (QualityReport),
/// "fractures" (InsertionReport), "intersections" (IntersectionReport), "warnings".

#include <string>

#include <nlohmann/json.hpp>

#include "dfnkit/mesher/two_scale_mesh.h"

namespace dfn::mesher {

/// The stats as a JSON object.
nlohmann::ordered_json stats_json(const TwoScaleStats& stats);

/// `json` as --stats writes it: indented by two spaces, a final newline; bytes that are not
/// UTF-8 become U+FFFD.
std::string json_text(const nlohmann::ordered_json& json);

}  // namespace dfn::mesher
