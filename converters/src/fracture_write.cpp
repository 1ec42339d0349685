// Fracture-list writers (fracture_write.h): PorePy CSV and the thesis' JSON, coordinates as
// shortest round-trip decimals.
#include "dfnkit/io/fracture_write.h"

#include <charconv>
#include <cmath>
#include <string>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

namespace dfn::io {

namespace {

void put(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put_point(std::string& out, const Point3& p, const char* separator) {
  put(out, p.x);
  out += separator;
  put(out, p.y);
  out += separator;
  put(out, p.z);
}

const char* grid_type_name(CellType t) {
  switch (t) {
    case CellType::Hexahedron: return "EHexahedral";
    case CellType::Tetrahedron: return "ETetrahedral";
    case CellType::Prism: return "EPrismatic";
    case CellType::Pyramid: return "EPyramidal";
    default: break;
  }
  throw kernel::InputError(std::string("a PZGenGrid cannot hold cells of type ") + to_string(t));
}

const char* limit_name(FractureLimit l) {
  switch (l) {
    case FractureLimit::Recovered: return "Erecovered";
    case FractureLimit::Extended: return "Eextended";
    case FractureLimit::Truncated: return "Etruncated";
  }
  return "Etruncated";
}

void check_finite(const FractureList& list) {
  for (const FractureSpec& f : list.fractures)
    for (const Point3& p : f.corners)
      if (!is_finite(p))
        throw kernel::InputError("fracture " + std::to_string(f.index) + ": a corner is not finite");
}

void put_grid(std::string& out, const GridSpec& g) {
  out += "  \"PZGenGrid\": {\n    \"Origin\": [";
  put_point(out, g.box.min, ", ");
  out += "],\n    \"Endpoint\": [";
  put_point(out, g.box.max, ", ");
  out += "],\n    \"Nels\": [" + std::to_string(g.cells[0]) + ", " + std::to_string(g.cells[1]) + ", " +
         std::to_string(g.cells[2]) + "],\n    \"MMeshType\": \"" + grid_type_name(g.cell_type) + "\"\n  },\n";
}

}  // namespace

std::string format_fractures_csv(const FractureList& list) {
  check_finite(list);
  std::string out;
  if (list.domain) {
    put_point(out, list.domain->min, ",");
    out += ',';
    put_point(out, list.domain->max, ",");
    out += '\n';
  }
  for (const FractureSpec& f : list.fractures) {
    for (std::size_t k = 0; k < f.corners.size(); ++k) {
      if (k) out += ',';
      put_point(out, f.corners[k], ",");
    }
    out += '\n';
  }
  return out;
}

std::string format_fractures_json(const FractureList& list, const FractureJsonWriteOptions& options) {
  check_finite(list);
  std::string out = "{\n";
  if (options.grid) put_grid(out, *options.grid);
  if (options.tol_dist) {
    out += "  \"TolDist\": ";
    put(out, *options.tol_dist);
    out += ",\n";
  }
  if (options.tol_angle) {
    out += "  \"TolAngle\": ";
    put(out, *options.tol_angle);
    out += ",\n";
  }
  out += "  \"Fractures\": [";
  for (std::size_t i = 0; i < list.fractures.size(); ++i) {
    const FractureSpec& f = list.fractures[i];
    out += i ? ",\n" : "\n";
    out += "    {\"Index\": " + std::to_string(f.index) + ", \"Limit\": \"" + limit_name(f.limit) +
           "\", \"MaterialID\": " + std::to_string(f.material_id) + ",\n     \"Nodes\": [";
    for (std::size_t k = 0; k < f.corners.size(); ++k) {
      out += k ? ", [" : "[";
      put_point(out, f.corners[k], ", ");
      out += ']';
    }
    out += "]}";
  }
  out += list.fractures.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

void write_fractures(const FractureList& list, const std::string& path, const FractureJsonWriteOptions& json_options) {
  const std::optional<FractureFormat> format = fracture_format_from_path(path);
  if (!format || *format == FractureFormat::Geo)
    throw kernel::InputError(path + ": fracture lists are written as .csv or .json");
  const std::string text =
      *format == FractureFormat::Csv ? format_fractures_csv(list) : format_fractures_json(list, json_options);
  AtomicOutputFile file(path);
  file.stream().write(text.data(), std::streamsize(text.size()));
  file.commit();
}

}  // namespace dfn::io
