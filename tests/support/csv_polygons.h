#pragma once
/// \file csv_polygons.h
/// Test-only reader of PorePy's fracture CSV (the Berre et al. 2021 benchmark files): first
/// row the domain box x0,y0,z0,x1,y1,z1, then one fracture per row with its corners
/// flattened (x, y, z, x, y, z, ...). Blank lines are skipped. Not a library reader: it
/// throws std::runtime_error with the file and line on anything unexpected.

#include <array>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dfnkit/kernel/point.h"

namespace dfn::test {

struct CsvNetwork {
  std::array<double, 6> domain{};                         ///< x0, y0, z0, x1, y1, z1
  std::vector<std::vector<kernel::Point3>> fractures;     ///< corners, in file order
};

/// Parses one comma-separated row of doubles (strtod: correctly rounded).
inline std::vector<double> parse_csv_row(const std::string& line, const std::string& where) {
  std::vector<double> values;
  const char* s = line.c_str();
  while (true) {
    while (*s == ' ' || *s == '\t') ++s;
    if (*s == '\0' || *s == '\r') break;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || errno == ERANGE) throw std::runtime_error(where + ": not a number at '" + s + "'");
    values.push_back(v);
    s = end;
    while (*s == ' ' || *s == '\t') ++s;
    if (*s == ',') ++s;
    else if (*s != '\0' && *s != '\r') throw std::runtime_error(where + ": expected ',' at '" + s + "'");
  }
  return values;
}

inline CsvNetwork read_csv_polygons(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CsvNetwork net;
  std::string line;
  int line_no = 0;
  bool have_domain = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    const std::vector<double> v = parse_csv_row(line, where);
    if (v.empty()) continue;
    if (!have_domain) {
      if (v.size() != 6) throw std::runtime_error(where + ": the domain row needs 6 values");
      for (int i = 0; i < 6; ++i) net.domain[std::size_t(i)] = v[std::size_t(i)];
      have_domain = true;
      continue;
    }
    if (v.size() % 3 != 0 || v.size() < 9)
      throw std::runtime_error(where + ": a fracture row needs 3k values, k >= 3; got " +
                               std::to_string(v.size()));
    std::vector<kernel::Point3> corners;
    for (std::size_t i = 0; i < v.size(); i += 3) corners.push_back({v[i], v[i + 1], v[i + 2]});
    net.fractures.push_back(std::move(corners));
  }
  if (!have_domain) throw std::runtime_error(path + ": empty file");
  return net;
}

}  // namespace dfn::test
