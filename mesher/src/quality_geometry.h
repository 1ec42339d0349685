#pragma once
// Geometry of the quality pass's operations (quality_pass.cpp): a star whose one node moves,
// its validity (exact orientations) and worst gamma, smoothing targets, and fans of
// constrained triangles around a sliding node. Private to the mesher.
#include <array>
#include <cstdint>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"
#include "quality_mesh.h"

namespace dfn::mesher::quality {

using kernel::Point3;

/// The rounded unit normal of the triangle (a, b, c); (0, 0, 0) for a flat one.
Point3 unit_normal(const Point3& a, const Point3& b, const Point3& c);

/// Tetrahedra sharing one moving node, at slot[i] of tets[i]; the node id stored there is
/// not read (the position is given to each query), so a node not created yet can move.
struct MovingStar {
  std::vector<Tet> tets;
  std::vector<std::uint8_t> slot;
  void clear() {
    tets.clear();
    slot.clear();
  }
  void add(const Tet& t, int s) {
    tets.push_back(t);
    slot.push_back(std::uint8_t(s));
  }
  std::size_t size() const { return tets.size(); }
};

/// Is the tetrahedron (nodes of t, slot s at p) positively oriented, exactly?
bool positive_with(const std::vector<Point3>& nodes, const Tet& t, int s, const Point3& p);
/// Gmsh gamma (kernel::tetrahedron_gamma_gmsh) of the tetrahedron t, slot s at p (s < 0: none).
double gamma_with(const std::vector<Point3>& nodes, const Tet& t, int s, const Point3& p);
/// Gmsh gamma of t as it is.
double gamma_of(const std::vector<Point3>& nodes, const Tet& t);

/// What an operation compares between the tetrahedra it removes and those it makes: the
/// worst gamma, and how many are below 0.1 and below the pass' target.
struct SetQuality {
  double worst = 1;
  int below_target = 0, below_0_1 = 0;
  void add(double g, double target) {
    worst = g < worst ? g : worst;
    below_target += g < target;
    below_0_1 += g < 0.1;
  }
};
/// The acceptance rule: a strictly higher worst gamma, and no more tetrahedra below 0.1 nor
/// below the target (so that no operation grows the low end of the histogram).
inline bool better(const SetQuality& a, const SetQuality& old) {
  return a.worst > old.worst && a.below_target <= old.below_target && a.below_0_1 <= old.below_0_1;
}
/// A SetQuality that marks a failed evaluation (worse than anything).
inline constexpr SetQuality kInvalid{-1, 0, 0};

/// The quality of the star with its node at p, or kInvalid when a tetrahedron is not
/// positively oriented (exact orient3d; all are checked before any gamma), or as soon as it
/// cannot be better() than `bound` (then no gamma is stored). When `gammas` is given, every
/// gamma is stored there and the evaluation does not stop early.
SetQuality star_quality(const std::vector<Point3>& nodes, const MovingStar& star, const Point3& p,
                        const SetQuality& bound, double target, std::vector<double>* gammas = nullptr);

/// Where smoothing tries to move the node (Laplacian-like targets, in that order): the
/// centroid of the other corners of the star's tetrahedra (each counted once per tetrahedron),
/// the mean of the ideal apexes (the point that would make each tetrahedron regular on its
/// face opposite the node), and the ideal apex of tetrahedron `worst`.
std::array<Point3, 3> smoothing_targets(const std::vector<Point3>& nodes, const MovingStar& star, std::size_t worst);

/// The link of a node's constrained triangles, as one cycle: link[i], link[i + 1] (cyclically)
/// are the other corners of one triangle.
struct FanScratch {
  std::vector<std::array<Node, 2>> edges;
  std::vector<Node> link;
  std::vector<std::uint8_t> used;
};
/// Orders undirected edges into one cycle of nodes (cycle[i], cycle[i + 1] cyclically are an
/// edge's ends). False when they are not exactly one simple cycle through every edge.
bool order_cycle(const std::vector<std::array<Node, 2>>& edges, std::vector<Node>& cycle,
                 std::vector<std::uint8_t>& used);
/// Orders the triangles [b, e) around node v into fan.link. False when they are not one
/// closed fan (a border, a pinch, a repeated link node) or more than kMaxFan.
inline constexpr int kMaxFan = 64;
bool order_fan(Node v, const ConstrainedTri* b, const ConstrainedTri* e, FanScratch& fan);
/// The common sign of the fan's triangles (p, link[i], link[i + 1]) projected along `axis`
/// (exact orient2d), or Zero when one is flat or two differ (the fan folds).
kernel::Sign fan_sign(const std::vector<Point3>& nodes, const FanScratch& fan, int axis, const Point3& p);

}  // namespace dfn::mesher::quality
