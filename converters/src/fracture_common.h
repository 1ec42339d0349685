#pragma once
// What the fracture-list readers (CSV, JSON, .geo) share: text helpers for messages, the
// cleaning and validation of each fracture's corners, the check of unique indices, and
// reading a whole file. Private to dfnkit::converters.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/parse_error.h"
#include "mapped_file.h"

namespace dfn::io::detail {

/// The largest fracture index (the model's).
constexpr int kMaxIndex = kMaxFractureIndex;

std::string lower(std::string_view s);
/// Without leading and trailing spaces, tabs and carriage returns.
std::string_view trim(std::string_view s);

/// Shortest text that reads back as the same double.
std::string fmt(double v);
std::string fmt(const Point3& p);

/// A piece of user text in a message: quoted, printable, at most `max` characters.
std::string quote_text(std::string_view s, std::size_t max = 40);

/// Parses a whole field as a double (from_chars syntax, plus a leading '+'). Values beyond
/// the double range become +-inf or 0 as strtod gives them, so that the polygon check names
/// them.
bool parse_double(std::string_view s, double& out);

/// Cleans and validates a fracture's corners; on failure throws a ParseError naming the file,
/// the line (of the offending corner when `corner_lines` gives it), the fracture and the
/// kernel's reason. `split_tolerance` > 0 also removes corners within that fraction of the
/// bounding-box diagonal of the segment between their neighbours (points a .geo writer split
/// an edge at). `corner_names` (optional) says what each input corner is, e.g. "Point(7)".
/// Returns how far the corners moved when options.project_to_plane projected them onto
/// their best-fit plane (0: not projected); the reader then adds projected_warning to its list.
[[nodiscard]] double validate_fracture(FractureSpec& f, const std::vector<int>& corner_lines,
                                       double split_tolerance, const FractureReadOptions& options,
                                       const std::vector<std::string>* corner_names = nullptr);

/// "fracture I (FILE:LINE) is not planar: projected ..." for a validate_fracture that moved it.
std::string projected_warning(const FractureSpec& f, double moved);

/// Fracture indices seen so far, with the line that defined each: a repeated index is an
/// error unless the options ask to renumber it (renumber_duplicates, after reading).
class IndexRegistry {
 public:
  explicit IndexRegistry(const FractureReadOptions& options) : renumber_(options.renumber_duplicate_indices) {}
  void add(const FractureSpec& f);

 private:
  bool renumber_;
  std::map<int, int> lines_;
};

/// Warnings for duplicate fractures (the same corners as an earlier one, in any order).
void warn_about_fractures(FractureList& list);

/// The corners of a nearly planar polygon moved onto its best-fit plane (Newell normal
/// through the centroid), when all lie within `tolerance` x diameter of it; else nullopt.
/// `moved` gets the largest move.
std::optional<std::vector<Point3>> project_onto_best_fit_plane(const std::vector<Point3>& corners, double tolerance,
                                                              double& moved);

/// Later repetitions of an index get the smallest index the list does not use.
void renumber_duplicates(FractureList& list);

/// The file at `path`, whole; `what` names it in the FileError that says why it cannot be.
MappedFile read_whole_file(const std::string& path, const char* what);

}  // namespace dfn::io::detail
