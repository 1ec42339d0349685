// PorePy's CSV fracture list (see fracture_csv.h): an optional domain row of six numbers,
// then one fracture a row, three coordinates per corner.

#include "dfnkit/io/fracture_csv.h"

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "fracture_common.h"

namespace dfn::io {

namespace {

using namespace detail;

// The fields of a row, trimmed, without the empty ones a spreadsheet pads rows with.
std::vector<std::string_view> split_fields(std::string_view row) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = row.find(',', start);
    fields.push_back(trim(row.substr(start, comma == std::string_view::npos ? row.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  while (!fields.empty() && fields.back().empty()) fields.pop_back();
  return fields;
}

std::vector<double> parse_fields(const std::vector<std::string_view>& fields, const std::string& what,
                                 const std::string& file, int line) {
  std::vector<double> values(fields.size());
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k].empty())
      throw ParseError(file, line, what + ": field " + std::to_string(k + 1) + " is empty");
    if (!parse_double(fields[k], values[k]))
      throw ParseError(file, line,
                       what + ": field " + std::to_string(k + 1) + " is not a number (" +
                           quote_text(fields[k]) + ")");
  }
  return values;
}

// The first row when it has six numbers: xmin, ymin, zmin, xmax, ymax, zmax.
Box domain_row(const std::vector<double>& values, const std::string& what, const std::string& file, int line) {
  for (std::size_t k = 0; k < 6; ++k)
    if (!std::isfinite(values[k]))
      throw ParseError(file, line,
                       what + ": field " + std::to_string(k + 1) + " is not finite (" +
                           fmt(values[k]) + ")");
  const Box box{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}};
  for (int axis = 0; axis < 3; ++axis)
    if (!(box.min[axis] < box.max[axis]))
      throw ParseError(file, line,
                       what + ": min must be below max on every axis (" +
                           std::string(1, char('x' + axis)) + ": " + fmt(box.min[axis]) +
                           " >= " + fmt(box.max[axis]) + ")");
  return box;
}

FractureSpec fracture_row(const std::vector<double>& values, int index, const std::string& what,
                          const std::string& file, int line, const FractureReadOptions& options) {
  if (index > kMaxIndex) throw ParseError(file, line, "too many fractures");
  if (values.size() % 3 != 0)
    throw ParseError(file, line,
                     what + ": " + std::to_string(values.size()) +
                         " numbers do not make whole corners (3 coordinates each)");
  FractureSpec f;
  f.index = index;
  f.limit = options.limit_for(FractureFormat::Csv);
  f.material_id = default_material_id(index);
  f.file = file;
  f.line = line;
  for (std::size_t k = 0; k + 2 < values.size(); k += 3)
    f.corners.push_back({values[k], values[k + 1], values[k + 2]});
  return f;
}

}  // namespace

FractureList parse_fractures_csv(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options) {
  FractureList out;
  IndexRegistry registry(options);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  bool first_row = true;
  int line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view row = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line;
    if (row.empty() || row[0] == '#') continue;
    const std::vector<std::string_view> fields = split_fields(row);
    if (fields.empty()) continue;

    const bool is_domain = first_row && fields.size() == 6;
    first_row = false;
    const int index = int(out.fractures.size());
    const std::string what = is_domain ? "domain row" : "fracture " + std::to_string(index);
    const std::vector<double> values = parse_fields(fields, what, file, line);
    if (is_domain) {
      out.domain = domain_row(values, what, file, line);
      continue;
    }
    FractureSpec f = fracture_row(values, index, what, file, line, options);
    registry.add(f);
    if (const double moved = validate_fracture(f, {}, 0, options); moved > 0)
      out.warnings.push_back(projected_warning(f, moved));
    out.fractures.push_back(std::move(f));
  }
  return out;
}

}  // namespace dfn::io
