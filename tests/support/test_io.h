#pragma once
// Helpers shared by the converters' tests: a full printer for Mesh (RapidCheck
// counterexamples, Catch messages), whole-file reads and writes, and running Debian's
// python3 (which has meshio and gmsh) on a script.
#include <cstdio>
#include <fstream>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/io/mesh.h"

namespace dfn::io {
// For RapidCheck counterexamples and Catch messages: everything, coordinates in hex.
inline std::ostream& operator<<(std::ostream& os, const Mesh& m) {
  os << "Mesh{" << m.node_count() << " nodes:";
  for (std::size_t i = 0; i < m.node_count(); ++i)
    os << " (" << std::hexfloat << m.nodes[i].x << ' ' << m.nodes[i].y << ' ' << m.nodes[i].z << std::defaultfloat << ')';
  os << "; node_tags:";
  for (auto t : m.node_tags) os << ' ' << t;
  os << "; " << m.cell_count() << " cells:";
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    os << " [" << to_string(m.cell_types[c]);
    for (int k = 0; k < m.cell_size(c); ++k) os << ' ' << m.cell(c)[k];
    os << " phys " << m.cell_physical[c] << " ent " << m.cell_entity[c];
    if (!m.cell_tags.empty()) os << " tag " << m.cell_tags[c];
    if (!m.cell_coarse_id.empty()) os << " coarse " << m.cell_coarse_id[c];
    os << ']';
  }
  os << "; groups:";
  for (const auto& g : m.physical_groups) os << " (" << g.dim << ", " << g.tag << ", \"" << g.name << "\")";
  return os << '}';
}
}  // namespace dfn::io

namespace dfn::test_io {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Runs Debian's python3 (which has meshio) on a script; returns its exit status.
inline int run_python(const std::string& scratch_dir, const std::string& script,
                      const std::vector<std::string>& args, std::string* output = nullptr) {
  const std::string file =
      scratch_dir + "/script_" + std::to_string(std::hash<std::string>()(script)) + ".py";
  spit(file, script);
  std::string cmd = std::string(DFNKIT_PYTHON) + " '" + file + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (output) *output = out;
  return status;
}

}  // namespace dfn::test_io
