#pragma once
// The quality pass's local operations on its working mesh (quality_mesh.h). Private to the
// mesher; quality_pass.cpp drives them.
//
// Each operation replaces a set of tetrahedra of one coarse element (a cavity) by others
// with the same boundary, or moves one node, and is accepted only when
//  - every new or moved tetrahedron is positively oriented, by the kernel's exact orient3d on
//    the double coordinates, and
//  - the worst gamma (kernel::tetrahedron_gamma_gmsh) of the new tetrahedra is strictly
//    above the worst of those they replace.
// Why validity implies containment: the cavity's boundary, as a chain of oriented triangles,
// is the same before and after (flips and splits keep every boundary face; a move keeps the
// star's link). Every point then lies in as many new tetrahedra as the winding number of that
// boundary, which is 1 inside the cavity and 0 outside, once all new tetrahedra are positive:
// the new ones tile exactly the cavity, with no overlap and nothing outside. No operation
// removes or crosses a constrained triangle (fracture surface, coarse skeleton, domain
// boundary), and these bound every coarse element, so each coarse element's tetrahedra keep
// tiling the region its constrained faces bound, and each new tetrahedron takes the coarse id
// of the cavity (all of one coarse element). A node sliding in a coarse face moves that
// boundary within the face's plane up to the rounding of kernel::lift_onto_plane (half an ulp
// of one coordinate); the fan check keeps the face's triangles tiling the same polygon.
#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "quality_geometry.h"
#include "quality_mesh.h"

namespace dfn::mesher::quality {

/// NotApplicable: the configuration does not allow the operation (a constraint, another
/// coarse element, an incomplete star). Rejected: tried, but a tetrahedron would not be
/// positive or the worst gamma would not improve. Accepted: done.
enum class Outcome { NotApplicable, Rejected, Accepted };

/// Largest ring of tetrahedra around an edge that edge removal replaces (2n - 4 new): 3-2 and
/// 4-4 flips. Rings of 5 to 7 were tried: on Table 4.2 they succeeded in 0.4 % of the
/// attempts (1 % on Berre case 3), at the cost of the most evaluations per attempt.
inline constexpr std::size_t kMaxRemovalRing = 4;
/// Largest ring of tetrahedra around an edge that a split replaces (2n new).
inline constexpr std::size_t kMaxSplitRing = 32;
/// Step lengths, as fractions of the way to each smoothing target, that a move tries.
inline constexpr double kMoveSteps[] = {1.0, 0.5, 0.25};

/// Buffers reused by every operation (no allocation per operation once warm).
struct Scratch {
  std::vector<Local> star, star2, ring;
  std::vector<std::array<Node, 2>> ring_edges;
  std::vector<Node> cycle;
  std::vector<std::uint8_t> used;
  MovingStar moving;
  std::vector<double> gammas;
  std::vector<Tet> new_tets, best_tets;
  std::vector<double> new_gammas, best_gammas;
  FanScratch fan;
  std::vector<Node> touched;  ///< on acceptance: the nodes of every tetrahedron changed
  Node moved = -1;            ///< on a move's acceptance: the node moved
  /// Attempts that failed in the current sweep, not repeated from another tetrahedron of the
  /// same face or edge in that sweep (membership only: the order never matters). Faces by
  /// their two tetrahedra (local ids, never reused), edges by edge_key.
  std::unordered_set<std::uint64_t> failed_flips, failed_removals, failed_splits;
  void new_sweep() {
    failed_flips.clear();
    failed_removals.clear();
    failed_splits.clear();
  }
};

/// 2-3 flip across the face of t opposite slot k: t and its neighbour there (one coarse
/// element, the face not constrained, the neighbour below the target too) become three
/// tetrahedra around the new edge joining their apexes (which must not be an edge already).
/// Needs a complete node on the face and a complete apex. (With a neighbour above the target
/// it succeeded about once in 10^4 attempts on Table 4.2.)
Outcome flip_2_3(QualityMesh& m, Local t, int k, Scratch& s);

/// Edge removal of t's edge (slots i, j): the ring of n = 3..kMaxRemovalRing tetrahedra
/// around it (one coarse element, a closed ring, the edge on no constrained triangle) becomes
/// the 2n - 4 tetrahedra of a fan of its link polygon from one link node q joined to both
/// ends: 3-2 for n = 3, 4-4 for n = 4. The best q is taken. `ring` returns n (0: no ring).
Outcome remove_edge(QualityMesh& m, Local t, int i, int j, Scratch& s, std::size_t& ring);

/// Smoothing of a free node, or sliding of a node in its plane (QualityMesh::planes): tries
/// the smoothing targets at kMoveSteps, the best valid position wins; a sliding node keeps
/// its constrained fan unfolded in the plane's projection and is lifted onto the plane
/// exactly (kernel::lift_onto_plane). Needs a complete node (free and sliding ones are).
Outcome move_node(QualityMesh& m, Node v, Scratch& s);

/// Split of t's edge (slots i, j) at a new node, at its midpoint or moved toward the ideal
/// apexes of its tetrahedra (split_position, quality_search.h):
/// every tetrahedron of the ring (one coarse element, closed, at most kMaxSplitRing, the
/// edge on no constrained triangle) is cut in two. The new node lies inside the coarse
/// element (inside the ring's union, which validity guarantees) and on no constraint.
Outcome split_edge(QualityMesh& m, Local t, int i, int j, Scratch& s);

/// Kills the tetrahedra [old_begin, old_end), adds `tets` (coarse element c, their gammas)
/// and lists the nodes of both in s.touched.
void replace(QualityMesh& m, const Local* old_begin, const Local* old_end, const std::vector<Tet>& tets,
             const std::vector<double>& gammas, Index c, Scratch& s);

/// The ring of tetrahedra around edge (a, b) into s.ring (and the link cycle, s.cycle, with
/// s.ring_edges[r] the link edge of s.ring[r]) when one of a, b is complete, every one is of
/// coarse element `coarse` and the link is one closed cycle of at most max_size edges.
bool edge_ring(const QualityMesh& m, Node a, Node b, Index coarse, std::size_t max_size, Scratch& s);

}  // namespace dfn::mesher::quality
