// The output groups of docs/mesher.md: the tetrahedra in their volume groups, the fracture
// surfaces (tagged with their MaterialID when it is free), the domain boundary, the coarse
// skeleton, the fracture boundaries and the intersections. Every (dimension, tag) names one
// group; tags are claimed in that order.
#include <algorithm>
#include <map>
#include <set>

#include "dfnkit/kernel/check.h"
#include "parallel.h"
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

// Cells appended per chunk of the parallel fills (a fixed size: the result does not depend
// on it, the work per task does).
constexpr std::size_t kCellChunk = 1 << 15;

// Appends n cells of one type, filled in parallel: fill(i, nodes, physical, entity, coarse)
// writes cell i's nodes and tags. The arrays grow as Mesh::add_cell grows them, once; the
// coarse ids are kept when the mesh has them or `coarse_ids`.
template <class Fill>
void append_cells(Mesh& out, CellType type, std::size_t n, bool coarse_ids, Fill&& fill) {
  DFN_ASSERT(out.cell_tags.empty(), "the volume mesh has no cell tags");
  const std::size_t c0 = out.cell_count();
  const int k = cell_node_count(type);
  const std::int64_t node0 = out.cell_offsets.back();
  coarse_ids = coarse_ids || !out.cell_coarse_id.empty();
  if (coarse_ids && out.cell_coarse_id.empty()) out.cell_coarse_id.assign(c0, -1);
  out.cell_types.resize(c0 + n, type);
  out.cell_offsets.resize(c0 + n + 1);
  out.cell_nodes.resize(std::size_t(node0) + k * n);
  out.cell_physical.resize(c0 + n);
  out.cell_entity.resize(c0 + n);
  if (coarse_ids) out.cell_coarse_id.resize(c0 + n);
  for_each_chunk(n, kCellChunk, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t c = c0 + i;
      const std::int64_t at = node0 + std::int64_t(k * (i + 1));
      out.cell_offsets[c + 1] = at;
      std::int64_t coarse = -1;
      fill(i, out.cell_nodes.data() + (at - k), out.cell_physical[c], out.cell_entity[c], coarse);
      if (coarse_ids) out.cell_coarse_id[c] = coarse;
    }
  });
}

// The domain boundary's triangles by the coarse mesh's boundary tag (0: none), and the
// coarse skeleton's (faces between coarse elements).
struct SkeletonTriangles {
  std::map<int, std::vector<Tri>> boundary;
  std::vector<Tri> skeleton;
};

// One chunk of faces' triangles: the skeleton's, and the boundary's with their tags.
struct ChunkTriangles {
  std::vector<Tri> skeleton;
  std::vector<std::pair<int, Tri>> boundary;
};

SkeletonTriangles skeleton_triangles(const SkeletonMesh& sk) {
  constexpr std::size_t kFaceChunk = 1 << 14;
  std::vector<ChunkTriangles> chunks(chunk_count(sk.face_count(), kFaceChunk));
  for_each_chunk(sk.face_count(), kFaceChunk, [&](std::size_t k, std::size_t begin, std::size_t end) {
    ChunkTriangles& out = chunks[k];
    std::vector<Tri> tris;
    for (Index f = Index(begin); f < Index(end); ++f) {
      const Face& fc = sk.face(f);
      if (!fc.is_youngest()) continue;
      if (sk.is_domain_boundary(f)) {
        tris.clear();
        face_triangles(fc, tris);
        for (const Tri& t : tris) out.boundary.push_back({fc.boundary_physical, t});
      } else if (sk.is_coarse_skeleton(f)) {
        face_triangles(fc, out.skeleton);
      }
    }
  });
  SkeletonTriangles out;  // in chunk order: the faces' order
  std::size_t n = 0;
  for (const ChunkTriangles& c : chunks) n += c.skeleton.size();
  out.skeleton.reserve(n);
  for (ChunkTriangles& c : chunks) {
    out.skeleton.insert(out.skeleton.end(), c.skeleton.begin(), c.skeleton.end());
    for (const auto& [tag, t] : c.boundary) out.boundary[tag].push_back(t);
    c = {};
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
  append_cells(state.mesh, CellType::Tetrahedron, state.tets.size(), true,
               [&](std::size_t t, std::int64_t* nodes, int& physical, int& entity, std::int64_t& coarse_id) {
                 const Index c = Index(state.tet_coarse[t]);
                 int phys = dfnmesh ? c + 1 : sk.coarse(c).physical;
                 if (!dfnmesh && phys <= 0) phys = 1;
                 std::copy(state.tets[t].begin(), state.tets[t].end(), nodes);
                 physical = phys;
                 entity = c + 1;
                 coarse_id = c;
               });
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
  append_cells(out, CellType::Triangle, tris.size(), false,
               [&](std::size_t i, std::int64_t* nodes, int& physical, int& ent, std::int64_t&) {
                 std::copy(tris[i].begin(), tris[i].end(), nodes);
                 physical = tag;
                 ent = entity;
               });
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
