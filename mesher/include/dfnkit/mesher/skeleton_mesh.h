#pragma once
/// \file skeleton_mesh.h
/// The mesh fractures are inserted into (thesis 3.1): the coarse volumes, the skeleton of
/// unique 2D faces and 1D ribs between them, each with a refinement tree, the rolodex of
/// faces around every rib, and the polyhedral volumes bounded by oriented youngest faces.
///
/// Everything is a flat array addressed by 32-bit indices:
/// - a *rib* joins two nodes; when split it gets two consecutive children;
/// - a *face* is a triangle or quadrilateral with its corner nodes and its ribs (edge k joins
///   corners k and k+1); when refined it gets consecutive children that cover it and keep
///   its orientation. Faces and ribs are never deleted: a refined one stays as a father, and
///   only youngest (unrefined) faces and ribs take part in conformity (thesis 3.1.1);
/// - a *card* is the pair (face f, edge k), numbered 4 f + k. The cards of the youngest faces
///   around one youngest rib form a circular list, the rib's rolodex, which is sorted by the
///   exact dihedral order about the rib when an algorithm needs the order;
/// - an *oriented face* is 2 f + s: side s = 0 is the half-space the face's normal points to
///   (right-hand rule over its corner order), s = 1 the other. Each youngest face has one
///   polyhedron on each side, or kExterior on the outside of the domain boundary;
/// - a *polyhedron* is a shell of oriented faces with a coarse element and a father
///   polyhedron. Its shell may list faces that have since been refined: their youngest
///   descendants, with the same orientation, are the actual shell.
///
/// Node coordinates are set once and never move (thesis 3.1, docs/kernel.md, exactness policy).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/mesh/mesh.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/mesh/sides.h"

namespace dfn::mesher {

using Index = std::int32_t;
inline constexpr Index kNone = -1;
/// The polyhedron on the outer side of a face on the domain boundary.
inline constexpr Index kExterior = -2;

/// 2 f + s: face f seen from side s.
using OrientedFace = std::int32_t;
inline constexpr OrientedFace oriented(Index face, int side) { return 2 * face + side; }
inline constexpr Index face_of(OrientedFace o) { return o >> 1; }
inline constexpr int side_of(OrientedFace o) { return o & 1; }
inline constexpr OrientedFace flipped(OrientedFace o) { return o ^ 1; }

/// 4 f + k: edge k of face f in the rolodex of that edge's rib.
using Card = std::int32_t;
inline constexpr Card card_of(Index face, int edge) { return 4 * face + edge; }
inline constexpr Index face_of_card(Card c) { return c >> 2; }
inline constexpr int edge_of_card(Card c) { return c & 3; }

struct Rib {
  std::array<Index, 2> nodes{kNone, kNone};
  Index father = kNone;
  Index first_child = kNone;  ///< children first_child, first_child + 1, or kNone
  Index split_node = kNone;   ///< the node between the two children
  Index first_card = kNone;   ///< one card of the rolodex, kNone when no youngest face uses it
  bool rolodex_sorted = false;
  bool is_youngest() const { return first_child == kNone; }
};

struct Face {
  CellType topology = CellType::Triangle;  ///< Triangle or Quadrilateral
  std::uint8_t reversed = 0;     ///< bit k: rib k runs from corner k+1 to corner k
  std::uint8_t child_count = 0;
  std::array<Index, 4> nodes{kNone, kNone, kNone, kNone};
  std::array<Index, 4> ribs{kNone, kNone, kNone, kNone};
  Index father = kNone;
  Index first_child = kNone;
  /// The polyhedron on side 0 (where the normal points) and on side 1.
  std::array<Index, 2> polyhedra{kNone, kNone};
  /// The coarse skeleton face it descends from (itself for coarse faces).
  Index coarse_face = kNone;
  /// Physical tag of the coarse mesh's boundary group it lies in, 0 when none; inherited.
  int boundary_physical = 0;
  int corner_count() const { return topology == CellType::Triangle ? 3 : 4; }
  bool is_youngest() const { return child_count == 0; }
};

/// A 3D element of the coarse mesh: its corners (Gmsh order) and its face sides mapped to
/// skeleton faces (NeoPZ face order).
struct CoarseElement {
  CellType topology = CellType::Hexahedron;
  std::array<Index, 8> nodes{};
  std::array<Index, 6> faces{};
  int physical = 0;  ///< the coarse mesh's physical tag
};

struct Polyhedron {
  Index coarse = kNone;  ///< coarse element that contains it
  Index father = kNone;  ///< the polyhedron it was split from
  bool convex = true;    ///< every internal dihedral angle at most pi (exact)
  bool alive = true;     ///< false once split into children
  int fracture = -1;     ///< index of the fracture whose insertion made it, -1 for coarse cells
  std::int32_t shell_begin = 0, shell_end = 0;  ///< range in SkeletonMesh::shells()
};

/// A child of a refined face: its 3 or 4 corner nodes, in the father's orientation.
struct FaceChild {
  std::array<Index, 4> nodes{kNone, kNone, kNone, kNone};
  int count = 3;
};

/// The skeleton mesh. Build it with `from_coarse_mesh`; refine it with `split_rib` and
/// `refine_face`; (re)build polyhedra with `assemble_polyhedron`.
class SkeletonMesh {
 public:
  /// Builds the skeleton of the 3D cells of `mesh` (tetrahedra, pyramids, prisms,
  /// hexahedra, positively oriented and conforming: see prepare_coarse_mesh): coarse element
  /// c is the c-th 3D cell. 2D cells that are faces of the volumes tag those faces with
  /// their physical group (`boundary_physical`); the others are counted in
  /// `unmatched_surface_cells`. Throws kernel::InputError naming the cell when a face is
  /// shared by more than two cells or two cells lie on the same side of a face.
  static SkeletonMesh from_coarse_mesh(const Mesh& mesh);

  // --- sizes and elements -------------------------------------------------------------
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t rib_count() const { return ribs_.size(); }
  std::size_t face_count() const { return faces_.size(); }
  std::size_t coarse_count() const { return coarse_.size(); }
  std::size_t polyhedron_count() const { return polyhedra_.size(); }
  const kernel::Point3& node(Index n) const { return nodes_[n]; }
  const std::vector<kernel::Point3>& nodes() const { return nodes_; }
  const Rib& rib(Index r) const { return ribs_[r]; }
  const Face& face(Index f) const { return faces_[f]; }
  const CoarseElement& coarse(Index c) const { return coarse_[c]; }
  const Polyhedron& polyhedron(Index p) const { return polyhedra_[p]; }
  std::span<const OrientedFace> shell(Index p) const {
    const Polyhedron& ph = polyhedra_[p];
    return {shells_.data() + ph.shell_begin, std::size_t(ph.shell_end - ph.shell_begin)};
  }
  /// Number of skeleton ribs and faces of the coarse mesh (they come first in the arrays).
  std::size_t coarse_rib_count() const { return coarse_ribs_; }
  std::size_t coarse_face_count() const { return coarse_faces_; }
  /// 2D cells of the input that are not faces of its volumes.
  std::size_t unmatched_surface_cells() const { return unmatched_surface_cells_; }

  /// Does face f lie between two different coarse elements (the coarse skeleton)?
  bool is_coarse_skeleton(Index f) const;
  /// Is face f on the domain boundary (one side is kExterior)?
  bool is_domain_boundary(Index f) const {
    const Index cf = faces_[f].coarse_face;
    if (cf == kNone) return false;
    return faces_[cf].polyhedra[0] == kExterior || faces_[cf].polyhedra[1] == kExterior;
  }

  // --- neighbourhood --------------------------------------------------------------------
  /// The coarse elements other than c that contain side s of c (thesis eq. 2.4.2), in
  /// increasing order.
  std::vector<Index> coarse_neighbours(Index c, int side) const;
  /// The rib joining nodes a and b among the youngest descendants of rib r, or kNone.
  Index find_youngest_rib(Index r, Index a, Index b) const;
  /// Appends the youngest descendants of face f (f itself when unrefined).
  void youngest_faces(Index f, std::vector<Index>& out) const;
  /// Appends the youngest descendants of rib r in order from r.nodes[0] to r.nodes[1].
  void youngest_ribs(Index r, std::vector<Index>& out) const;
  /// The oriented youngest faces of polyhedron p's shell (refined shell faces expanded).
  void youngest_shell(Index p, std::vector<OrientedFace>& out) const;

  // --- rolodex ----------------------------------------------------------------------------
  /// The rib of a card.
  Index rib_of_card(Card c) const { return faces_[face_of_card(c)].ribs[edge_of_card(c)]; }
  /// Does the card's face edge run along its rib's direction (nodes[0] to nodes[1])?
  bool card_aligned(Card c) const { return !((faces_[face_of_card(c)].reversed >> edge_of_card(c)) & 1); }
  /// A point of the card's face off the rib's line (the corner opposite the edge).
  const kernel::Point3& card_point(Card c) const;
  /// The next card around the rolodex (increasing angle once sorted).
  Card next_card(Card c) const { return card_next_[c]; }
  /// The previous card around the rolodex (decreasing angle once sorted).
  Card previous_card(Card c) const;
  /// Number of cards around rib r.
  int rolodex_size(Index r) const;
  /// Sorts rib r's rolodex by increasing right-handed angle about nodes[0] -> nodes[1],
  /// exactly (kernel::DihedralOrder). Throws AssertionError if two faces overlap.
  void sort_rolodex(Index r);
  /// Sorts every rolodex not sorted yet.
  void sort_all_rolodexes();

  // --- refinement -------------------------------------------------------------------------
  /// Appends a node (coordinates are never changed afterwards).
  Index add_node(const kernel::Point3& p);
  /// Splits youngest rib r at node n into (nodes[0], n) and (n, nodes[1]); returns the
  /// first child. The faces using r must then be refined (conformity).
  Index split_rib(Index r, Index n);
  /// Refines youngest face f into `children` (corner nodes in f's orientation) that tile it.
  /// Child edges on f's boundary must be youngest descendants of f's ribs; interior edges
  /// get new ribs, one per edge shared by two children. Children inherit f's polyhedra,
  /// coarse face and boundary tag; the rolodexes of the ribs involved are updated (and
  /// marked unsorted). Returns the first child.
  Index refine_face(Index f, std::span<const FaceChild> children);
  /// Adds a new youngest face inside the domain (a piece of fracture surface) with the given
  /// 3 or 4 corners. Its edges reuse the youngest rib joining their ends when `existing`
  /// names it (one entry per edge, kNone for a new rib). Both sides start without a
  /// polyhedron: assemble them afterwards. Returns its index.
  Index add_face(const FaceChild& corners, std::span<const Index> existing);

  // --- polyhedra --------------------------------------------------------------------------
  /// Thesis Algorithm 3.1.1: collects the shell that contains oriented youngest face
  /// `start`, walking from each face to the next card of each of its ribs' rolodexes
  /// (sorted on demand), assigns the new polyhedron to every collected oriented face, and
  /// tags it non-convex when an internal dihedral angle exceeds pi. Returns its index. The
  /// polyhedra that previously owned the collected faces are marked not alive and the first
  /// of them becomes the father.
  /// `fracture` is recorded in Polyhedron::fracture (for messages).
  Index assemble_polyhedron(OrientedFace start, Index coarse, int fracture = -1);
  /// The polyhedron on a side of a youngest face.
  Index polyhedron_of(OrientedFace o) const { return faces_[face_of(o)].polyhedra[side_of(o)]; }

  // --- validity ---------------------------------------------------------------------------
  /// Checks every invariant listed in this header (refinement trees, rib/face agreement,
  /// rolodex rings, polyhedra on both sides of each youngest face and in their shells,
  /// closed shells). Returns false and says what is wrong in `why` on the first failure.
  bool is_valid(std::string* why = nullptr) const;
  /// Around rib r (its rolodex sorted first), does every side of every face meet, across
  /// the angle to the next face that way, the same polyhedron on that face's facing side?
  /// When not, two polyhedra overlap along r (a face lies inside another polyhedron): the
  /// exact order of the faces contradicts who owns them. Returns a face that disagrees, or
  /// kNone.
  Index rolodex_disagreement(Index r);

  // --- transactions -------------------------------------------------------------------------
  /// Starts recording changes so that `rollback` can undo them: a fracture's insertion is
  /// tried, and undone when exact checks refuse what it made (fracture_insertion.h). The
  /// arrays are append-only, so their sizes and the first value of every existing entry
  /// changed afterwards are all that is kept: the cost is that of the changes, not the mesh.
  void begin_transaction();
  /// Restores the mesh as it was at begin_transaction and stops recording.
  void rollback();
  /// Keeps the changes and stops recording.
  void commit();
  bool in_transaction() const { return journal_.active; }

 private:
  // Existing entries as they were before the transaction's first change to them.
  struct Journal {
    bool active = false;
    std::size_t nodes = 0, ribs = 0, faces = 0, cards = 0, polyhedra = 0, shells = 0;
    std::vector<std::pair<Index, Rib>> ribs_before;
    std::vector<std::pair<Index, Face>> faces_before;
    std::vector<std::pair<Card, Card>> cards_before;
    std::vector<std::pair<Index, Polyhedron>> polyhedra_before;
  };
  // Writable entries, recorded in the journal first when it is active.
  Rib& rib_to_change(Index r);
  Face& face_to_change(Index f);
  Card& card_to_change(Card c);
  Polyhedron& polyhedron_to_change(Index p);

  Index new_rib(Index a, Index b, Index father);
  void link_card(Card c);
  void unlink_card(Card c);

  std::vector<kernel::Point3> nodes_;
  std::vector<Rib> ribs_;
  std::vector<Face> faces_;
  std::vector<Card> card_next_;  // 4 per face; kNone for unused slots and non-youngest faces
  std::vector<CoarseElement> coarse_;
  std::vector<Polyhedron> polyhedra_;
  std::vector<OrientedFace> shells_;
  // Coarse elements around each node (CSR), for neighbour queries.
  std::vector<Index> node_coarse_offsets_;
  std::vector<Index> node_coarse_;
  std::size_t coarse_ribs_ = 0, coarse_faces_ = 0, unmatched_surface_cells_ = 0;
  Journal journal_;
};

/// The triangles of face f in its orientation: itself, or a quadrilateral's two triangles
/// split by the smallest-id diagonal rule (tetrahedral_split's quad_diagonal), which the
/// volume mesh applies on both sides of every face.
void face_triangles(const Face& f, std::vector<std::array<Index, 3>>& out);

/// The triangles of polyhedron p's youngest shell (face_triangles of each face), oriented so
/// that their right-hand normals point out of p. `shell` is scratch; it holds p's youngest
/// shell on return.
void outward_shell_triangles(const SkeletonMesh& mesh, Index p, std::vector<OrientedFace>& shell,
                             std::vector<std::array<Index, 3>>& out);

}  // namespace dfn::mesher
