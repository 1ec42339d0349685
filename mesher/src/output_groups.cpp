// The output groups of docs/mesher.md: the tetrahedra in their volume groups, the fracture
// surfaces (tagged with their MaterialID when it is free), the domain boundary, the coarse
// skeleton, the fracture boundaries and the intersections. Every (dimension, tag) names one
// group; tags are claimed in that order.
#include <algorithm>
#include <map>
#include <set>

#include "two_scale_steps.h"

namespace dfn::mesher {
namespace {

// The physical groups claimed so far, by (dimension, tag).
class GroupTable {
 public:
  bool taken(int dim, int tag) const { return groups_.count({dim, tag}) > 0; }
  // The first free tag from `from` (at least 1).
  int fresh_tag(int dim, int from) const {
    int t = std::max(from, 1);
    while (taken(dim, t)) ++t;
    return t;
  }
  void name(int dim, int tag, std::string name) { groups_[{dim, tag}] = std::move(name); }
  // A fresh tag from 1, named.
  int add(int dim, std::string name) {
    const int t = fresh_tag(dim, 1);
    groups_[{dim, t}] = std::move(name);
    return t;
  }
  void write(Mesh& out) const {
    for (const auto& [key, name] : groups_) out.physical_groups.push_back({key.first, key.second, name});
  }

 private:
  std::map<std::pair<int, int>, std::string> groups_;
};

// The domain boundary's triangles by the coarse mesh's boundary tag (0: none), and the
// coarse skeleton's (faces between coarse elements).
struct SkeletonTriangles {
  std::map<int, std::vector<Tri>> boundary;
  std::vector<Tri> skeleton;
};

SkeletonTriangles skeleton_triangles(const SkeletonMesh& sk) {
  SkeletonTriangles out;
  out.skeleton.reserve(2 * sk.face_count());
  std::vector<Tri> tris;
  for (Index f = 0; f < Index(sk.face_count()); ++f) {
    const Face& fc = sk.face(f);
    if (!fc.is_youngest()) continue;
    if (sk.is_domain_boundary(f)) {
      tris.clear();
      face_triangles(fc, tris);
      auto& v = out.boundary[fc.boundary_physical];
      v.insert(v.end(), tris.begin(), tris.end());
    } else if (sk.is_coarse_skeleton(f)) {
      face_triangles(fc, out.skeleton);
    }
  }
  return out;
}

// Sized once: growing vectors of millions of entries costs copies and fresh pages.
void reserve_cells(TwoScaleState& state) {
  std::size_t tri_cells = 0;
  for (const auto& sf : state.surfaces) tri_cells += sf.triangles.size() + sf.edge_uses.size();
  const std::size_t faces = 2 * state.skeleton.face_count();
  const std::size_t cells = state.tets.size() + tri_cells + faces;
  Mesh& out = state.mesh;
  out.cell_types.reserve(cells);
  out.cell_offsets.reserve(cells + 1);
  out.cell_physical.reserve(cells);
  out.cell_entity.reserve(cells);
  out.cell_coarse_id.reserve(cells);
  out.cell_nodes.reserve(4 * state.tets.size() + 3 * (tri_cells + faces));
}

// 3D: the tetrahedra in the coarse mesh's volume groups, else "matrix"; dfnmesh: one group
// c<k> per coarse element. Entity: the coarse element (1-based).
void write_volumes(const Mesh& coarse, TwoScaleState& state, bool dfnmesh, GroupTable& groups) {
  const SkeletonMesh& sk = state.skeleton;
  for (std::size_t t = 0; t < state.tets.size(); ++t) {
    const Index c = Index(state.tet_coarse[t]);
    int phys = dfnmesh ? c + 1 : sk.coarse(c).physical;
    if (!dfnmesh && phys <= 0) phys = 1;
    state.mesh.add_cell(CellType::Tetrahedron, state.tets[t].data(), phys, c + 1, -1, c);
  }
  if (dfnmesh) {
    for (Index c = 0; c < Index(sk.coarse_count()); ++c) groups.name(3, c + 1, coarse_element_name(c));
    return;
  }
  std::map<int, std::string> coarse_names;
  for (const auto& g : coarse.physical_groups)
    if (g.dim == 3) coarse_names[g.tag] = g.name;
  std::set<int> used;
  for (Index c = 0; c < Index(sk.coarse_count()); ++c) used.insert(sk.coarse(c).physical <= 0 ? 1 : sk.coarse(c).physical);
  for (int tag : used) groups.name(3, tag, coarse_names.count(tag) ? coarse_names[tag] : volume_group_name(tag));
}

// 2D coarse boundary groups keep their tags; they are claimed first.
void claim_boundary_tags(const Mesh& coarse, const SkeletonTriangles& faces, GroupTable& groups) {
  std::map<int, std::string> boundary_names;
  for (const auto& g : coarse.physical_groups)
    if (g.dim == 2) boundary_names[g.tag] = g.name;
  for (const auto& [tag, v] : faces.boundary)
    if (tag > 0) groups.name(2, tag, boundary_names.count(tag) ? boundary_names[tag] : "boundary_" + std::to_string(tag));
}

// Fracture surfaces: their MaterialID when free, else a fresh tag (with a warning).
std::vector<int> claim_fracture_tags(TwoScaleState& state, const Parameters& parameters, GroupTable& groups) {
  std::vector<int> tags(state.fractures.size());
  for (std::size_t i = 0; i < state.fractures.size(); ++i) {
    const Fracture& f = state.fractures[i];
    int tag = f.material_id;
    if (groups.taken(2, tag)) {
      const int t2 = groups.fresh_tag(2, tag);
      state.warnings.push_back("fracture " + std::to_string(f.index) + ": MaterialID " + std::to_string(tag) +
                               " is taken by another group; its surface is tagged " + std::to_string(t2));
      tag = t2;
    }
    tags[i] = tag;
    groups.name(2, tag, fracture_surface_name(f.index, parameters.names));
  }
  return tags;
}

void add_triangles(Mesh& out, const std::vector<Tri>& tris, int tag, int entity) {
  for (const Tri& t : tris) {
    const std::int64_t n[3] = {t[0], t[1], t[2]};
    out.add_cell(CellType::Triangle, n, tag, entity);
  }
}

// 2D cells, one entity each: every fracture surface, each boundary tag (untagged: the
// domain boundary group), the coarse skeleton.
void write_surfaces(TwoScaleState& state, const SkeletonTriangles& faces, const std::vector<int>& fracture_tags,
                    GroupTable& groups, OutputReport& report) {
  int entity = 1;
  for (std::size_t i = 0; i < state.surfaces.size(); ++i) {
    add_triangles(state.mesh, state.surfaces[i].triangles, fracture_tags[i], entity++);
    report.fracture_triangles += state.surfaces[i].triangles.size();
  }
  for (const auto& [tag, v] : faces.boundary) {
    const int t = tag == 0 ? groups.add(2, kDomainBoundaryGroup) : tag;
    add_triangles(state.mesh, v, t, entity++);
    report.domain_boundary_triangles += v.size();
  }
  add_triangles(state.mesh, faces.skeleton, groups.add(2, kSkeletonGroup), entity++);
  report.skeleton_triangles = faces.skeleton.size();
}

// 1D cells, one entity each: every non-empty fracture's boundary (edges of one surface
// triangle), then every intersection path.
void write_lines(TwoScaleState& state, const Parameters& parameters, GroupTable& groups, OutputReport& report) {
  int entity = 1;
  for (std::size_t i = 0; i < state.fractures.size(); ++i) {
    const FractureSurface& surface = state.surfaces[i];
    if (surface.triangles.empty()) continue;
    const int t = groups.add(1, fracture_boundary_name(state.fractures[i].index, parameters.names));
    std::vector<EdgeKey> keys;
    for (const auto& [key, uses] : surface.edge_uses)
      if (uses == 1) keys.push_back(key);
    std::sort(keys.begin(), keys.end());
    for (EdgeKey k : keys) {
      const auto e = edge_nodes(k);
      const std::int64_t n[2] = {e[0], e[1]};
      state.mesh.add_cell(CellType::Line, n, t, entity);
    }
    report.boundary_edges += keys.size();
    ++entity;
  }
  for (const IntersectionPath& path : state.paths) {
    const int a = std::min(state.fractures[path.i].index, state.fractures[path.j].index);
    const int b = std::max(state.fractures[path.i].index, state.fractures[path.j].index);
    const int t = groups.add(1, intersection_name(a, b, parameters.names));
    for (const auto& e : path.edges) {
      const std::int64_t n[2] = {e[0], e[1]};
      state.mesh.add_cell(CellType::Line, n, t, entity);
    }
    report.intersection_edges += path.edges.size();
    ++entity;
  }
}

}  // namespace

OutputReport build_output_groups(const Mesh& coarse, TwoScaleState& state, const Parameters& parameters) {
  OutputReport report;
  GroupTable groups;
  reserve_cells(state);
  write_volumes(coarse, state, parameters.names == OutputNames::Dfnmesh, groups);
  const SkeletonTriangles faces = skeleton_triangles(state.skeleton);
  claim_boundary_tags(coarse, faces, groups);
  const std::vector<int> fracture_tags = claim_fracture_tags(state, parameters, groups);
  write_surfaces(state, faces, fracture_tags, groups, report);
  write_lines(state, parameters, groups, report);
  groups.write(state.mesh);
  report.nodes = state.mesh.nodes.size();
  report.tetrahedra = state.tets.size();
  return report;
}

}  // namespace dfn::mesher
