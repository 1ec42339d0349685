// Thesis 3.5: fracture-fracture intersections. The pairs in contact (exactly, or within
// TolDist), and for each the shortest path by Boost.Graph Dijkstra over the edges both
// surfaces share, between the nodes nearest to the ends of the contact segment.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <optional>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/polygon_intersection.h"
#include "parallel.h"
#include "two_scale_steps.h"

namespace dfn::mesher {
namespace {

using PairEdges = std::map<std::pair<std::size_t, std::size_t>, std::vector<EdgeKey>>;

// Edges on two or more surfaces, by pair of fractures (positions, i < j): one sort of all
// surface edges.
PairEdges shared_edges_by_pair(const std::vector<FractureSurface>& surfaces) {
  std::vector<std::pair<EdgeKey, std::size_t>> all;
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    for (const auto& [key, uses] : surfaces[i].edge_uses) all.push_back({key, i});
  std::sort(all.begin(), all.end());
  PairEdges shared;
  for (std::size_t a = 0; a < all.size();) {
    std::size_t b = a;
    while (b < all.size() && all[b].first == all[a].first) ++b;
    for (std::size_t x = a; x < b; ++x)
      for (std::size_t y = x + 1; y < b; ++y) shared[{all[x].second, all[y].second}].push_back(all[a].first);
    a = b;
  }
  return shared;
}

using Box = std::array<double, 6>;  // min x, y, z, max x, y, z

/// Relative to the coordinates' magnitude: contacts closer than this are contacts at any
/// TolDist (the check of a survey allows TolDist + 1e-12 x the box's magnitude).
constexpr double kContactRoundingFloor = 1e-12;

// Bounding boxes, to skip pairs that are obviously apart before the exact contact test,
// with a margin of 2 TolDist and contact_box_margin of the diameter.
std::vector<Box> contact_boxes(const std::vector<Fracture>& fractures, const Parameters& parameters) {
  std::vector<Box> boxes(fractures.size());
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    Box& b = boxes[i];
    b = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
    for (const auto& p : fractures[i].polygon.corners()) {
      b[0] = std::min(b[0], p.x), b[1] = std::min(b[1], p.y), b[2] = std::min(b[2], p.z);
      b[3] = std::max(b[3], p.x), b[4] = std::max(b[4], p.y), b[5] = std::max(b[5], p.z);
    }
    const double diameter = std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
    const double margin = 2 * parameters.tol_dist + parameters.contact_box_margin * diameter;
    for (int k = 0; k < 3; ++k) b[k] -= margin, b[k + 3] += margin;
  }
  return boxes;
}

bool boxes_apart(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a[k + 3] < b[k] || b[k + 3] < a[k]) return true;
  return false;
}

// The distance within which two fractures are in contact: TolDist, and at least the
// rounding of their coordinates (the corners are lifted onto each polygon's exact plane, so
// fractures given with a common edge meet along it only up to rounding; insertion makes
// them share nodes at TolDist 0 too, within kRoundingFloor of a rib).
double contact_tolerance(const Box& a, const Box& b, const Parameters& parameters) {
  double magnitude = 0;
  for (int k = 0; k < 6; ++k) magnitude = std::max({magnitude, std::fabs(a[k]), std::fabs(b[k])});
  return std::max(parameters.tol_dist, kContactRoundingFloor * magnitude);
}

struct Segment {
  kernel::Point3 a, b;
};

// The segment to approximate: the exact intersection, or the contact within tolerance;
// none (with the reason in is.problem) when the contact is a point or an area.
std::optional<Segment> contact_segment(const kernel::PolygonContact& contact, IntersectionStats& is) {
  if (contact.kind == kernel::ContactKind::Intersecting) {
    if (contact.intersection.shape == kernel::OverlapShape::Segment)
      return Segment{contact.intersection.ends[0].rounded, contact.intersection.ends[1].rounded};
    if (contact.contact.source == kernel::ContactSource::EdgeOnFace && !(contact.contact.a == contact.contact.b))
      return Segment{contact.contact.a, contact.contact.b};
    is.problem = contact.intersection.shape == kernel::OverlapShape::Polygon ? "coplanar overlap: no intersection line"
                                                                             : "the fractures touch at a point";
    return std::nullopt;
  }
  if (!(contact.contact.a == contact.contact.b)) return Segment{contact.contact.a, contact.contact.b};
  is.problem = "the fractures come within tolerance at a point only";
  return std::nullopt;
}

// The graph of the shared edges `keys`: its nodes (skeleton numbers, sorted) and its edges
// in local numbers, weighted by length.
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;
struct SharedGraph {
  std::vector<Index> verts;
  Graph g;
};

SharedGraph shared_graph(const SkeletonMesh& sk, const std::vector<EdgeKey>& keys) {
  std::vector<std::array<Index, 2>> shared;
  for (EdgeKey key : keys) shared.push_back(edge_nodes(key));
  std::sort(shared.begin(), shared.end());
  SharedGraph sg;
  for (auto& e : shared) {
    sg.verts.push_back(e[0]);
    sg.verts.push_back(e[1]);
  }
  std::sort(sg.verts.begin(), sg.verts.end());
  sg.verts.erase(std::unique(sg.verts.begin(), sg.verts.end()), sg.verts.end());
  auto local = [&](Index n) { return int(std::lower_bound(sg.verts.begin(), sg.verts.end(), n) - sg.verts.begin()); };
  sg.g = Graph(sg.verts.size());
  for (auto& e : shared)
    boost::add_edge(local(e[0]), local(e[1]), kernel::distance_inexact(sk.node(e[0]), sk.node(e[1])), sg.g);
  return sg;
}

// The ends of the path in one connected piece of the shared edges: its nodes nearest to the
// segment's ends (distinct when the piece has two nodes or more), and how far they are.
struct PieceEnds {
  int s = -1, e = -1;
  bool shorter_than_edges = false;  // both ends were nearest to one node
  double miss = std::numeric_limits<double>::infinity();
};

// For every piece (component numbers `component`, `pieces` of them), its ends; a piece that
// is one node has none.
std::vector<PieceEnds> piece_ends(const SkeletonMesh& sk, const SharedGraph& sg, const std::vector<int>& component,
                                  int pieces, const Segment& segment) {
  std::vector<PieceEnds> ends(static_cast<std::size_t>(pieces));
  std::vector<double> ds(static_cast<std::size_t>(pieces), std::numeric_limits<double>::infinity()), de = ds;
  for (int v = 0; v < int(sg.verts.size()); ++v) {
    const auto c = std::size_t(component[std::size_t(v)]);
    const double a = kernel::distance_inexact(sk.node(sg.verts[std::size_t(v)]), segment.a);
    const double b = kernel::distance_inexact(sk.node(sg.verts[std::size_t(v)]), segment.b);
    if (a < ds[c]) ds[c] = a, ends[c].s = v;
    if (b < de[c]) de[c] = b, ends[c].e = v;
  }
  // An intersection shorter than the edges around it: both ends are nearest to one node.
  // Its far end then goes to the next nearest node of the piece.
  for (auto& pe : ends) pe.shorter_than_edges = pe.s == pe.e;
  std::fill(de.begin(), de.end(), std::numeric_limits<double>::infinity());
  for (int v = 0; v < int(sg.verts.size()); ++v) {
    const auto c = std::size_t(component[std::size_t(v)]);
    if (!ends[c].shorter_than_edges || v == ends[c].s) continue;
    const double b = kernel::distance_inexact(sk.node(sg.verts[std::size_t(v)]), segment.b);
    if (b < de[c]) de[c] = b, ends[c].e = v;
  }
  for (std::size_t c = 0; c < ends.size(); ++c) {
    if (ends[c].s == ends[c].e) continue;
    ends[c].miss = kernel::distance_inexact(sk.node(sg.verts[std::size_t(ends[c].s)]), segment.a) +
                   kernel::distance_inexact(sk.node(sg.verts[std::size_t(ends[c].e)]), segment.b);
  }
  return ends;
}

// The shortest path in one piece between its ends, as edges from its start.
void piece_path(const SharedGraph& sg, const PieceEnds& ends, std::vector<std::array<Index, 2>>& path) {
  std::vector<int> pred(sg.verts.size());
  std::vector<double> dist(sg.verts.size());
  boost::dijkstra_shortest_paths(sg.g, ends.s, boost::predecessor_map(pred.data()).distance_map(dist.data()));
  DFN_ASSERT(pred[std::size_t(ends.e)] != ends.e, "the ends of a piece are connected");
  path.clear();
  for (int v = ends.e; v != ends.s; v = pred[std::size_t(v)])
    path.push_back({sg.verts[std::size_t(pred[std::size_t(v)])], sg.verts[std::size_t(v)]});
  std::reverse(path.begin(), path.end());
}

// The shortest path over the shared edges `keys` between the graph nodes nearest to the
// segment's ends, as edges from its start. Snapping can leave the shared edges in several
// pieces along the contact; a group is one connected chain (docs/mesher.md), so it is then
// the path of the piece whose ends come nearest to the segment's (the sum of the two
// distances; ties by node order), with a warning. Empty, with the reason in is.problem, when
// no piece has two nodes.
std::vector<std::array<Index, 2>> shortest_path(const SkeletonMesh& sk, const std::vector<EdgeKey>& keys,
                                                const Segment& segment, IntersectionStats& is,
                                                std::vector<std::string>& warnings) {
  const SharedGraph sg = shared_graph(sk, keys);
  std::vector<int> component(sg.verts.size());
  const int pieces = sg.verts.empty() ? 0 : int(boost::connected_components(sg.g, component.data()));
  const std::vector<PieceEnds> ends = piece_ends(sk, sg, component, pieces, segment);
  // The first piece with the smallest miss (pieces of one node have an infinite one).
  std::size_t best = ends.size();
  for (std::size_t c = 0; c < ends.size(); ++c)
    if (ends[c].s != ends[c].e && (best == ends.size() || ends[c].miss < ends[best].miss)) best = c;
  std::vector<std::array<Index, 2>> path;
  if (best == ends.size()) {
    is.problem = "both ends of the intersection are nearest to one node";
    return path;
  }
  const std::string name = "intersection " + std::to_string(is.i) + "-" + std::to_string(is.j);
  if (ends[best].shorter_than_edges)
    warnings.push_back(name + ": shorter than the mesh edges around it; approximated by the shared edges nearest to it");
  piece_path(sg, ends[best], path);
  if (pieces > 1)
    warnings.push_back(name + ": its shared edges are in " + std::to_string(pieces) +
                       " pieces (snapping moved them apart); the group is the one nearest to the contact's ends");
  return path;
}

}  // namespace

IntersectionReport find_intersections(TwoScaleState& state, const Parameters& parameters) {
  IntersectionReport report;
  const std::vector<Fracture>& fractures = state.fractures;
  const PairEdges shared_edges = shared_edges_by_pair(state.surfaces);
  const std::vector<Box> boxes = contact_boxes(fractures, parameters);
  // The pairs (i, j > i) of one i per task, into row i; the rows are joined in i order, so
  // the lists are those of the loop in pair order whatever the thread count.
  struct Row {
    std::vector<IntersectionStats> intersections;
    std::vector<IntersectionPath> paths;
    std::vector<std::string> warnings;
  };
  std::vector<Row> rows(fractures.size());
  for_each_chunk(fractures.size(), 1, [&](std::size_t i, std::size_t, std::size_t) {
    Row& row = rows[i];
    for (std::size_t j = i + 1; j < fractures.size(); ++j) {
      if (state.surfaces[i].triangles.empty() || state.surfaces[j].triangles.empty()) continue;
      if (boxes_apart(boxes[i], boxes[j])) continue;
      const double tolerance = contact_tolerance(boxes[i], boxes[j], parameters);
      const auto contact = kernel::find_polygon_contact(fractures[i].polygon, fractures[j].polygon, tolerance);
      if (contact.kind == kernel::ContactKind::Apart) continue;
      IntersectionStats is;
      is.i = std::min(fractures[i].index, fractures[j].index);
      is.j = std::max(fractures[i].index, fractures[j].index);
      is.contact = contact.kind == kernel::ContactKind::Intersecting ? "intersecting" : "within tolerance";
      is.distance = contact.closest.distance;
      if (const auto segment = contact_segment(contact, is)) {
        const auto it = shared_edges.find({i, j});
        if (it == shared_edges.end()) {
          is.problem = "the two surfaces share no edge";
        } else if (auto path = shortest_path(state.skeleton, it->second, *segment, is, row.warnings); !path.empty()) {
          is.edges = path.size();
          row.paths.push_back({i, j, std::move(path)});
        }
      }
      if (!is.problem.empty())
        row.warnings.push_back("intersection " + std::to_string(is.i) + "-" + std::to_string(is.j) + ": " + is.problem);
      row.intersections.push_back(is);
    }
  });
  for (Row& row : rows) {
    report.intersections.insert(report.intersections.end(), row.intersections.begin(), row.intersections.end());
    std::move(row.paths.begin(), row.paths.end(), std::back_inserter(state.paths));
    std::move(row.warnings.begin(), row.warnings.end(), std::back_inserter(state.warnings));
  }
  return report;
}

}  // namespace dfn::mesher
