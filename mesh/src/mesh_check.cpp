#include "dfnkit/mesh/mesh_check.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/kernel/rolodex.h"

namespace dfn {

namespace {

using dfn::kernel::Sign;

struct FaceRecord {
  std::array<std::int64_t, 4> key;  // sorted node indices, -1 first for triangles
  std::int64_t cell;
  std::int8_t local;
};

struct PointHash {
  std::size_t operator()(const Point3& p) const {
    auto h = [](double v) { return std::hash<double>()(v == 0 ? 0.0 : v); };  // -0 == 0
    return h(p.x) * 1000003u ^ h(p.y) * 998244353u ^ h(p.z);
  }
};

}  // namespace

MeshCheckReport check_mesh(const Mesh& mesh, std::size_t max_messages) {
  MeshCheckReport r;
  r.nodes = mesh.node_count();
  auto problem = [&](const std::string& m) {
    if (r.problems.size() < max_messages) r.problems.push_back(m);
  };
  auto node_name = [&](std::int64_t i) { return "node " + std::to_string(mesh.node_tag(std::size_t(i))); };
  auto cell_name = [&](std::int64_t c) {
    return std::string(to_string(mesh.cell_types[std::size_t(c)])) + " " +
           std::to_string(mesh.cell_tag(std::size_t(c)));
  };

  {  // duplicate nodes, exactly
    std::unordered_map<Point3, std::size_t, PointHash> seen;
    seen.reserve(mesh.node_count());
    for (std::size_t i = 0; i < mesh.node_count(); ++i) {
      auto [it, fresh] = seen.emplace(mesh.nodes[i], i);
      if (!fresh) {
        ++r.duplicate_nodes;
        problem(node_name(std::int64_t(i)) + " has the same coordinates as " + node_name(std::int64_t(it->second)));
      }
    }
  }

  std::vector<char> used(mesh.node_count(), 0);
  std::vector<FaceRecord> faces;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const CellType t = mesh.cell_types[c];
    ++r.cells_by_type[std::size_t(t)];
    const std::int64_t* n = mesh.cell(c);
    for (int k = 0; k < mesh.cell_size(c); ++k) used[std::size_t(n[k])] = 1;
    if (cell_dimension(t) != 3) continue;
    const auto P = [&](int k) -> const Point3& { return mesh.nodes[std::size_t(n[k])]; };
    const CornerTetrahedra& ct = corner_tetrahedra(t);
    for (int k = 0; k < ct.count; ++k) {
      const int* q = ct.tets[k];
      if (dfn::kernel::orient3d(P(q[0]), P(q[1]), P(q[2]), P(q[3])) != Sign::Positive) {
        ++r.inverted_cells;
        problem(cell_name(std::int64_t(c)) + " is inverted or degenerate at its corner " + node_name(n[q[0]]));
        break;
      }
    }
    const VolumeTetrahedra& ts = volume_tetrahedra(t);
    for (int k = 0; k < ts.count; ++k) {
      const int* q = ts.tets[k];
      r.volume_inexact += kernel::tetrahedron_volume_inexact(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
    }
    const FaceTable& ft = outward_faces(t);
    for (int f = 0; f < ft.count; ++f) {
      FaceRecord rec{{-1, -1, -1, -1}, std::int64_t(c), std::int8_t(f)};
      for (int k = 0; k < 4; ++k)
        if (ft.nodes[f][k] >= 0) rec.key[std::size_t(k)] = n[ft.nodes[f][k]];
      std::sort(rec.key.begin(), rec.key.end());
      faces.push_back(rec);
    }
  }
  for (std::size_t i = 0; i < used.size(); ++i) r.unused_nodes += !used[i];

  // Faces: sort by key, count runs.
  std::sort(faces.begin(), faces.end(), [](const FaceRecord& a, const FaceRecord& b) {
    return std::tie(a.key, a.cell) < std::tie(b.key, b.cell);
  });
  struct BoundaryEdge {
    std::int64_t lo, hi;   // sorted edge nodes
    std::int64_t a, b, p;  // the edge as the face runs it (a -> b), and the face's next node
    std::int64_t cell;
  };
  std::vector<BoundaryEdge> edges;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    const std::size_t uses = j - i;
    if (uses == 2) {
      ++r.interior_faces;
    } else if (uses > 2) {
      ++r.overshared_faces;
      problem("a face of " + cell_name(faces[i].cell) + " is shared by " + std::to_string(uses) + " cells");
    } else {
      ++r.boundary_faces;
      const FaceRecord& f = faces[i];
      const std::int64_t* n = mesh.cell(std::size_t(f.cell));
      const int* local = outward_faces(mesh.cell_types[std::size_t(f.cell)]).nodes[f.local];
      const int m = local[3] < 0 ? 3 : 4;
      for (int k = 0; k < m; ++k) {
        const std::int64_t a = n[local[k]], b = n[local[(k + 1) % m]], p = n[local[(k + 2) % m]];
        edges.push_back({std::min(a, b), std::max(a, b), a, b, p, f.cell});
      }
    }
    i = j;
  }
  // A closed boundary surface uses every edge exactly twice; two faces folded onto each other
  // (angle zero about their common edge) mean an internal, non-conforming interface.
  std::sort(edges.begin(), edges.end(), [](const BoundaryEdge& x, const BoundaryEdge& y) {
    return std::tie(x.lo, x.hi, x.cell) < std::tie(y.lo, y.hi, y.cell);
  });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::string edge_name = "edge " + node_name(edges[i].lo) + " - " + node_name(edges[i].hi);
    if (j - i != 2) {
      ++r.open_boundary_edges;
      problem(edge_name + " lies on " + std::to_string(j - i) +
              " boundary face(s), not 2: the mesh is not conforming there (hanging node?)");
    } else {
      const Point3& a = mesh.nodes[std::size_t(edges[i].a)];
      const Point3& b = mesh.nodes[std::size_t(edges[i].b)];
      const Point3& p = mesh.nodes[std::size_t(edges[i].p)];
      const Point3& q = mesh.nodes[std::size_t(edges[i + 1].p)];
      // Degenerate faces (collinear corners) were reported with their cell; no angle then.
      if (a != b && !dfn::kernel::are_collinear(a, b, p) && !dfn::kernel::are_collinear(a, b, q) &&
          dfn::kernel::dihedral_turn(a, b, p, q) == dfn::kernel::DihedralTurn::Zero) {
        ++r.folded_boundary_edges;
        problem(edge_name + ": two boundary faces (of " + cell_name(edges[i].cell) + " and " +
                cell_name(edges[i + 1].cell) + ") overlap: a face is met by non-matching faces");
      }
    }
    i = j;
  }
  return r;
}

std::string format_report(const MeshCheckReport& r) {
  std::ostringstream s;
  s << "nodes: " << r.nodes << " (" << r.duplicate_nodes << " duplicate, " << r.unused_nodes << " unused)\n";
  s << "cells:";
  bool first = true;
  for (int t = 0; t < kCellTypeCount; ++t)
    if (r.cells_by_type[std::size_t(t)]) {
      s << (first ? " " : ", ") << r.cells_by_type[std::size_t(t)] << ' ' << to_string(CellType(t));
      first = false;
    }
  if (first) s << " none";
  s << "\n";
  s << "volume: " << r.volume_inexact << " (" << r.inverted_cells << " inverted or degenerate cells)\n";
  s << "faces: " << r.interior_faces << " interior, " << r.boundary_faces << " boundary, "
    << r.overshared_faces << " shared by more than two cells\n";
  s << "boundary: " << r.open_boundary_edges << " open edges, " << r.folded_boundary_edges << " folded edges\n";
  for (const std::string& p : r.problems) s << "problem: " << p << "\n";
  s << (r.ok() ? "check: ok\n" : "check: FAILED\n");
  return s.str();
}

}  // namespace dfn
