// dfnconvert info: what a mesh holds, in a few lines: nodes, cells by type, physical groups
// with their sizes, the bounding box, coarse elements, and the quality of its tetrahedra.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <set>

#include "common.h"
#include "commands.h"
#include "dfnkit/kernel/quality.h"

namespace dfnconvert {

CLI::App* add_info_command(CLI::App& app, InfoCommandLine& cli) {
  auto* info = app.add_subcommand("info", "Summarise a mesh: cells by type, groups with sizes, bounding box, quality");
  info->add_option("MESH", cli.mesh, "Mesh (any readable format)")->required()->check(CLI::ExistingFile);
  info->footer(
      "Examples:\n"
      "  dfnconvert info examples/coarse.msh\n"
      "  dfnconvert -q mesh --fractures examples/two_fractures.csv -o info_example.vtu && dfnconvert info info_example.vtu");
  return info;
}

namespace {

void print_groups(const dfn::io::Mesh& mesh) {
  std::map<std::pair<int, int>, std::size_t> size;  // (dim, tag) -> cells
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)  // bounded: the cells
    ++size[{dfn::cell_dimension(mesh.cell_types[c]), mesh.cell_physical[c]}];
  std::cout << "groups: " << mesh.physical_groups.size() << '\n';
  for (const auto& g : mesh.physical_groups) {
    const auto it = size.find({g.dim, g.tag});
    std::cout << "  " << g.dim << "D " << g.tag << " \"" << g.name << "\": " << (it == size.end() ? 0 : it->second)
              << " cells\n";
  }
}

void print_quality(const dfn::io::Mesh& mesh) {
  double lo = std::numeric_limits<double>::infinity(), sum = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {  // bounded: the cells
    if (mesh.cell_types[c] != dfn::CellType::Tetrahedron) continue;
    const std::int64_t* v = mesh.cell(c);
    const double g = dfn::kernel::tetrahedron_gamma_gmsh(mesh.nodes[std::size_t(v[0])], mesh.nodes[std::size_t(v[1])],
                                                         mesh.nodes[std::size_t(v[2])], mesh.nodes[std::size_t(v[3])]);
    lo = std::min(lo, g);
    sum += g;
    ++n;
  }
  if (n > 0) std::cout << "tetrahedron gamma (Gmsh): min " << lo << " mean " << sum / double(n) << '\n';
}

}  // namespace

int run_info(const InfoCommandLine& cli) {
  const dfn::io::Mesh mesh = read_with_progress(cli.mesh);
  std::cout << cli.mesh << ": " << to_string(dfn::io::detect_format(cli.mesh)) << ", " << mesh.node_count()
            << " nodes, " << mesh.cell_count() << " cells\n";
  std::map<dfn::CellType, std::size_t> by_type;
  for (const dfn::CellType t : mesh.cell_types) ++by_type[t];  // bounded: the cells
  for (const auto& [t, n] : by_type) std::cout << "  " << n << ' ' << dfn::to_string(t) << '\n';
  print_groups(mesh);
  if (!mesh.nodes.empty()) {
    dfn::Point3 lo = mesh.nodes[0], hi = mesh.nodes[0];
    for (const auto& p : mesh.nodes) {  // bounded: the nodes
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    std::cout << "bounding box: " << lo.x << ',' << lo.y << ',' << lo.z << ',' << hi.x << ',' << hi.y << ',' << hi.z
              << '\n';
  }
  if (!mesh.cell_coarse_id.empty()) {
    std::set<std::int64_t> coarse(mesh.cell_coarse_id.begin(), mesh.cell_coarse_id.end());
    coarse.erase(-1);
    std::cout << "coarse elements: " << coarse.size() << '\n';
  }
  print_quality(mesh);
  return kOk;
}

}  // namespace dfnconvert
