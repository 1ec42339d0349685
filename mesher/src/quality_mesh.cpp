// The quality pass's working mesh (quality_mesh.h): region, incidence, constraints and the
// mobility of each vertex.
#include "quality_mesh.h"

#include <algorithm>
#include <unordered_map>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/plane_lift.h"
#include "quality_geometry.h"

namespace dfn::mesher::quality {

QualityMesh::QualityMesh(TwoScaleState& state, const std::vector<double>& gamma, double target)
    : nodes(state.mesh.nodes), target_(target) {
  build_region(state, gamma, target);
  build_incidence();
  collect_constraints(state);
  classify_vertices(state);
}

std::int32_t QualityMesh::add_vertex(Node n) {
  std::int32_t& v = local_of_node_[std::size_t(n)];
  if (v < 0) {
    v = std::int32_t(vertices_.size());
    vertices_.push_back({});
    vertices_.back().node = n;
  }
  return v;
}

void QualityMesh::build_region(const TwoScaleState& state, const std::vector<double>& gamma, double target) {
  const auto& all = state.tets;
  const std::size_t n_nodes = nodes.size();
  // ring[n]: the ring of node n around the tetrahedra below target (255: none). Each sweep is
  // one pass over the tetrahedra; kCompleteRings sweeps in all.
  std::vector<std::uint8_t> ring(n_nodes, 255);
  for (std::size_t t = 0; t < all.size(); ++t)
    if (gamma[t] < target)
      for (std::int64_t n : all[t]) ring[std::size_t(n)] = 0;
  for (int r = 1; r < kCompleteRings; ++r) {
    for (const auto& t : all) {
      bool touches = false;
      for (std::int64_t n : t) touches |= ring[std::size_t(n)] < r;
      if (!touches) continue;
      for (std::int64_t n : t) ring[std::size_t(n)] = std::min<std::uint8_t>(ring[std::size_t(n)], std::uint8_t(r));
    }
  }
  local_of_node_.assign(n_nodes, -1);
  for (std::size_t t = 0; t < all.size(); ++t) {
    bool touches = false;
    for (std::int64_t n : all[t]) touches |= ring[std::size_t(n)] < kCompleteRings;
    if (!touches) continue;
    Tet tet;
    for (int k = 0; k < 4; ++k) {
      tet[std::size_t(k)] = Node(all[t][std::size_t(k)]);
      const std::int32_t v = add_vertex(tet[std::size_t(k)]);
      vertices_[std::size_t(v)].complete = ring[std::size_t(all[t][std::size_t(k)])] < kCompleteRings;
    }
    tets_.push_back(tet);
    coarse_.push_back(Index(state.tet_coarse[t]));
    gamma_.push_back(gamma[t]);
    dead_.push_back(0);
    origin_.push_back(std::int64_t(t));
  }
}

void QualityMesh::build_incidence() {
  std::vector<std::int32_t> count(vertices_.size() + 1, 0);
  for (const Tet& t : tets_)
    for (Node n : t) ++count[std::size_t(local_of_node_[std::size_t(n)]) + 1];
  for (std::size_t v = 0; v < vertices_.size(); ++v) count[v + 1] += count[v];
  incidence_.resize(std::size_t(count.back()));
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    vertices_[v].inc_begin = count[v];
    vertices_[v].inc_end = count[v];
  }
  for (Local t = 0; t < Local(tets_.size()); ++t)
    for (Node n : tets_[std::size_t(t)]) {
      VertexData& vd = vertices_[std::size_t(local_of_node_[std::size_t(n)])];
      incidence_[std::size_t(vd.inc_end++)] = t;
    }
}

void QualityMesh::collect_constraints(const TwoScaleState& state) {
  std::vector<ConstrainedTri> raw;
  auto in_region = [&](const Tri& t) {
    return local_of_node_[std::size_t(t[0])] >= 0 || local_of_node_[std::size_t(t[1])] >= 0 ||
           local_of_node_[std::size_t(t[2])] >= 0;
  };
  for (std::size_t i = 0; i < state.surfaces.size(); ++i)
    for (const Tri& t : state.surfaces[i].triangles)
      if (in_region(t)) raw.push_back({{t[0], t[1], t[2]}, std::int32_t(i)});
  // The faces build_output_groups writes from the skeleton (domain boundary, coarse skeleton).
  const SkeletonMesh& sk = state.skeleton;
  std::vector<Tri> tris;
  for (Index f = 0; f < Index(sk.face_count()); ++f) {
    const Face& fc = sk.face(f);
    if (!fc.is_youngest()) continue;
    bool near = false;
    for (int k = 0; k < fc.corner_count(); ++k) near |= local_of_node_[std::size_t(fc.nodes[std::size_t(k)])] >= 0;
    if (!near || !(sk.is_domain_boundary(f) || sk.is_coarse_skeleton(f))) continue;
    tris.clear();
    face_triangles(fc, tris);
    for (const Tri& t : tris) raw.push_back({{t[0], t[1], t[2]}, -1 - fc.coarse_face});
  }
  // Grouped by region vertex: one copy per region corner.
  std::vector<std::int32_t> count(vertices_.size() + 1, 0);
  for (const ConstrainedTri& c : raw)
    for (Node n : c.nodes)
      if (const std::int32_t v = local_of_node_[std::size_t(n)]; v >= 0) ++count[std::size_t(v) + 1];
  for (std::size_t v = 0; v < vertices_.size(); ++v) count[v + 1] += count[v];
  constraints_.resize(std::size_t(count.back()));
  for (std::size_t v = 0; v < vertices_.size(); ++v) vertices_[v].cons_begin = vertices_[v].cons_end = count[v];
  for (const ConstrainedTri& c : raw)
    for (Node n : c.nodes)
      if (const std::int32_t v = local_of_node_[std::size_t(n)]; v >= 0)
        constraints_[std::size_t(vertices_[std::size_t(v)].cons_end++)] = c;
}

namespace {

// The plane of coarse face f when its corners are exactly coplanar and a lift axis exists.
bool coarse_face_plane(const SkeletonMesh& sk, Index f, SlidePlane& out) {
  const Face& fc = sk.face(f);
  const kernel::Point3 &a = sk.node(fc.nodes[0]), &b = sk.node(fc.nodes[1]), &c = sk.node(fc.nodes[2]);
  if (kernel::are_collinear(a, b, c)) return false;
  if (fc.corner_count() == 4 && kernel::orient3d(a, b, c, sk.node(fc.nodes[3])) != kernel::Sign::Zero) return false;
  const int axis = kernel::lift_axis(a, b, c);
  if (axis < 0) return false;
  out.plane = kernel::PlaneClassifier(a, b, c);
  out.axis = axis;
  out.unit_normal = unit_normal(a, b, c);
  return true;
}

}  // namespace

void QualityMesh::classify_vertices(const TwoScaleState& state) {
  const SkeletonMesh& sk = state.skeleton;
  for (Index c = 0; c < Index(sk.coarse_count()); ++c) {
    const CoarseElement& el = sk.coarse(c);
    for (int k = 0; k < cell_node_count(el.topology); ++k)
      if (const std::int32_t v = local_of_node_[std::size_t(el.nodes[std::size_t(k)])]; v >= 0)
        vertices_[std::size_t(v)].coarse_node = true;
  }
  planes_.reserve(state.fractures.size());
  for (const Fracture& f : state.fractures) {
    const auto& pl = f.polygon.plane();
    planes_.push_back({pl, f.polygon.projection_axis(), unit_normal(pl.a(), pl.b(), pl.c())});
  }
  fracture_planes_ = planes_.size();
  std::unordered_map<Index, std::int32_t> face_plane;  // coarse face -> plane (lookup only)
  FanScratch fan;
  for (VertexData& vd : vertices_) {
    vd.mobility = Mobility::Fixed;
    if (!vd.complete || vd.coarse_node) continue;
    const ConstrainedTri* b = constraints_.data() + vd.cons_begin;
    const ConstrainedTri* e = constraints_.data() + vd.cons_end;
    if (b == e) {
      vd.mobility = Mobility::Free;
      continue;
    }
    const std::int32_t source = b->source;
    if (!std::all_of(b, e, [&](const ConstrainedTri& c) { return c.source == source; })) continue;
    std::int32_t plane = source;
    if (source < 0) {
      const Index f = -1 - source;
      auto [it, inserted] = face_plane.try_emplace(f, -1);
      if (inserted) {
        SlidePlane sp;
        if (coarse_face_plane(sk, f, sp)) {
          it->second = std::int32_t(planes_.size());
          planes_.push_back(sp);
        }
      }
      plane = it->second;
      if (plane < 0) continue;
    }
    // Inside its constraint: the triangles close one fan, convex-free but not folded in the
    // plane's projection (kernel checks at the current position).
    if (!order_fan(vd.node, b, e, fan)) continue;
    if (fan_sign(nodes, fan, planes_[std::size_t(plane)].axis, nodes[std::size_t(vd.node)]) == kernel::Sign::Zero)
      continue;
    vd.mobility = Mobility::Sliding;
    vd.plane = plane;
  }
}

Local QualityMesh::add(const Tet& t, Index coarse, double gamma) {
  const Local id = Local(tets_.size());
  tets_.push_back(t);
  coarse_.push_back(coarse);
  gamma_.push_back(gamma);
  dead_.push_back(0);
  for (Node n : t) {
    VertexData& vd = vertices_[std::size_t(local_of_node_[std::size_t(n)])];
    extra_tet_.push_back(id);
    extra_next_.push_back(vd.extra);
    vd.extra = std::int32_t(extra_tet_.size() - 1);
  }
  return id;
}

Node QualityMesh::add_node(const kernel::Point3& p) {
  const Node n = Node(nodes.size());
  nodes.push_back(p);
  local_of_node_.push_back(-1);
  const std::int32_t v = add_vertex(n);
  VertexData& vd = vertices_[std::size_t(v)];
  vd.complete = true;
  vd.mobility = Mobility::Free;
  vd.inc_begin = vd.inc_end = 0;
  vd.cons_begin = vd.cons_end = 0;
  return n;
}

void QualityMesh::star(Node n, std::vector<Local>& out) const {
  out.clear();
  const VertexData& vd = vertices_[std::size_t(local_of_node_[std::size_t(n)])];
  for (std::int32_t k = vd.inc_begin; k < vd.inc_end; ++k)
    if (!dead_[std::size_t(incidence_[std::size_t(k)])]) out.push_back(incidence_[std::size_t(k)]);
  for (std::int32_t k = vd.extra; k >= 0; k = extra_next_[std::size_t(k)])
    if (!dead_[std::size_t(extra_tet_[std::size_t(k)])]) out.push_back(extra_tet_[std::size_t(k)]);
}

const ConstrainedTri* QualityMesh::constraints_begin(Node n) const {
  return constraints_.data() + vertices_[std::size_t(local_of_node_[std::size_t(n)])].cons_begin;
}
const ConstrainedTri* QualityMesh::constraints_end(Node n) const {
  return constraints_.data() + vertices_[std::size_t(local_of_node_[std::size_t(n)])].cons_end;
}

namespace {
bool has(const ConstrainedTri& c, Node n) { return c.nodes[0] == n || c.nodes[1] == n || c.nodes[2] == n; }
}  // namespace

bool QualityMesh::face_constrained(Node a, Node b, Node c) const {
  for (const ConstrainedTri* t = constraints_begin(a); t != constraints_end(a); ++t)
    if (has(*t, b) && has(*t, c)) return true;
  return false;
}

bool QualityMesh::edge_constrained(Node a, Node b) const {
  for (const ConstrainedTri* t = constraints_begin(a); t != constraints_end(a); ++t)
    if (has(*t, b)) return true;
  return false;
}

void QualityMesh::write_back(TwoScaleState& state) const {
  std::vector<std::int64_t> freed;
  for (std::size_t t = 0; t < origin_.size(); ++t)
    if (dead_[t]) freed.push_back(origin_[t]);  // increasing: the region was collected in order
  auto& tets = state.tets;
  auto& coarse = state.tet_coarse;
  std::size_t used = 0;
  for (std::size_t t = origin_.size(); t < tets_.size(); ++t) {
    if (dead_[t]) continue;
    const std::array<std::int64_t, 4> tet{tets_[t][0], tets_[t][1], tets_[t][2], tets_[t][3]};
    if (used < freed.size()) {
      tets[std::size_t(freed[used])] = tet;
      coarse[std::size_t(freed[used])] = coarse_[t];
      ++used;
    } else {
      tets.push_back(tet);
      coarse.push_back(coarse_[t]);
    }
  }
  if (used == freed.size()) return;
  // More killed than added: remove the slots left over, keeping the order of the others.
  std::size_t out = std::size_t(freed[used]), next = used;
  for (std::size_t t = out; t < tets.size(); ++t) {
    if (next < freed.size() && std::size_t(freed[next]) == t) {
      ++next;
      continue;
    }
    tets[out] = tets[t];
    coarse[out] = coarse[t];
    ++out;
  }
  tets.resize(out);
  coarse.resize(out);
}

}  // namespace dfn::mesher::quality
