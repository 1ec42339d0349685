// Thesis 3.5: fracture-fracture intersections. The pairs in contact (exactly, or within
// TolDist), and for each the shortest path by Boost.Graph Dijkstra over the edges both
// surfaces share, between the nodes nearest to the ends of the contact segment.
#include <algorithm>
#include <iterator>
#include <limits>
#include <map>
#include <optional>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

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

// The shortest path over the shared edges `keys` between the graph nodes nearest to the
// segment's ends, as edges from its start; empty with the reason in is.problem when there is
// none.
std::vector<std::array<Index, 2>> shortest_path(const SkeletonMesh& sk, const std::vector<EdgeKey>& keys,
                                                const Segment& segment, IntersectionStats& is,
                                                std::vector<std::string>& warnings) {
  std::vector<std::array<Index, 2>> shared;
  for (EdgeKey key : keys) shared.push_back(edge_nodes(key));
  std::sort(shared.begin(), shared.end());
  std::vector<Index> verts;
  for (auto& e : shared) {
    verts.push_back(e[0]);
    verts.push_back(e[1]);
  }
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  auto local = [&](Index n) { return int(std::lower_bound(verts.begin(), verts.end(), n) - verts.begin()); };
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph g(verts.size());
  for (auto& e : shared) boost::add_edge(local(e[0]), local(e[1]), kernel::distance_inexact(sk.node(e[0]), sk.node(e[1])), g);
  auto nearest = [&](const kernel::Point3& p, int skip = -1) {
    int best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (int v = 0; v < int(verts.size()); ++v) {
      if (v == skip) continue;
      const double d = kernel::distance_inexact(sk.node(verts[v]), p);
      if (d < bd) {
        bd = d;
        best = v;
      }
    }
    return best;
  };
  const int s = nearest(segment.a);
  int e = nearest(segment.b);
  // An intersection shorter than the edges around it: both ends are nearest to one node.
  // Approximate it by the path to the next nearest node to its far end.
  if (s == e && verts.size() >= 2) {
    e = nearest(segment.b, s);
    warnings.push_back("intersection " + std::to_string(is.i) + "-" + std::to_string(is.j) +
                       ": shorter than the mesh edges around it; approximated by the shared edges nearest to it");
  }
  std::vector<int> pred(verts.size());
  std::vector<double> dist(verts.size());
  boost::dijkstra_shortest_paths(g, s, boost::predecessor_map(pred.data()).distance_map(dist.data()));
  std::vector<std::array<Index, 2>> path;
  if (s == e) {
    is.problem = "both ends of the intersection are nearest to one node";
  } else if (pred[e] == e) {
    is.problem = "the shared edges do not connect the intersection's ends";
  } else {
    for (int v = e; v != s; v = pred[v]) path.push_back({verts[pred[v]], verts[v]});
    std::reverse(path.begin(), path.end());
  }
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
      const auto contact = kernel::find_polygon_contact(fractures[i].polygon, fractures[j].polygon, parameters.tol_dist);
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
