// Thesis 3.2.3 to 3.3.3 over a set of polyhedra: the skeleton conformed to the fracture's
// cut through them, then Algorithm 3.3.1, MeshFractureSurface: one sub-polygon per
// polyhedron, its faces added to the surface and the polyhedron split in two (Algorithm
// 3.1.1), or its retry planned, or it is left out.
#include <algorithm>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

// The cut faces of polyhedron p's shell (before refinement), and the ribs to split or snap,
// listed once in `ribs`.
std::vector<CutFace> shell_cut_faces(const SkeletonMesh& m, Scratch& s, Index p, std::vector<Index>& ribs) {
  std::vector<CutFace> out;
  std::vector<OrientedFace> shell;
  m.youngest_shell(p, shell);
  for (OrientedFace o : shell) {
    const Index g = face_of(o);
    const Face& fc = m.face(g);
    Index pair[2] = {kNone, kNone};
    int k2 = 0;
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Index r = fc.ribs[k];
      if (s.rib_state(r) == 0) continue;
      if (k2 < 2) pair[k2] = r;
      ++k2;
      if (!s.rib_listed[r]) {
        s.rib_listed.set(r, 1);
        ribs.push_back(r);
      }
    }
    DFN_ASSERT(k2 == 0 || k2 == 2, "a convex face has no or two straddling ribs");
    if (k2 == 2) {
      s.face_in_cut_shell.set(g, 1);
      out.push_back({g, pair[0], pair[1]});
    }
  }
  return out;
}

// The cut faces of every polyhedron of `cut`, and the ribs to split or snap, sorted.
std::vector<Index> collect_cut_faces(const SkeletonMesh& m, Scratch& s, const std::vector<Index>& cut,
                                     std::vector<std::vector<CutFace>>& cut_faces) {
  s.face_in_cut_shell.clear();
  cut_faces.resize(cut.size());
  std::vector<Index> ribs;
  s.rib_listed.clear();
  for (std::size_t i = 0; i < cut.size(); ++i) cut_faces[i] = shell_cut_faces(m, s, cut[i], ribs);
  s.rib_listed.clear();
  std::sort(ribs.begin(), ribs.end());
  return ribs;
}

// The triangles of a piece become faces of the mesh and of the surface; diagonals shared by
// two triangles get one rib.
void add_piece(SkeletonMesh& m, Fracture& f, const Piece& piece, std::vector<Index>& new_faces) {
  std::vector<std::pair<std::pair<Index, Index>, Index>> diagonals;
  const int n = int(piece.nodes.size());
  for (const auto& t : piece.tris) {
    FaceChild c;
    c.count = 3;
    c.nodes = {t[0], t[1], t[2], kNone};
    Index existing[3];
    std::array<int, 3> pending{-1, -1, -1};
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3];
      existing[k] = kNone;
      for (int j = 0; j < n; ++j) {
        const Index x = piece.nodes[j], y = piece.nodes[(j + 1) % n];
        if ((x == a && y == b) || (x == b && y == a)) existing[k] = piece.ribs[j];
      }
      if (existing[k] != kNone) continue;
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      for (const auto& d : diagonals)
        if (d.first == key) existing[k] = d.second;
      if (existing[k] == kNone) pending[k] = 1;
    }
    const Index nf = m.add_face(c, existing);
    for (int k = 0; k < 3; ++k)
      if (pending[k] == 1) {
        const Index a = t[k], b = t[(k + 1) % 3];
        diagonals.push_back({{std::min(a, b), std::max(a, b)}, m.face(nf).ribs[k]});
      }
    new_faces.push_back(nf);
    f.surface.push_back(nf);
    ++f.new_triangles;
  }
}

// The incorporated faces (their youngest descendants) and the pieces' new triangles join the
// surface. Returns the new faces.
std::vector<Index> add_to_surface(SkeletonMesh& m, Fracture& f, const PolyhedronCut& cut) {
  std::vector<Index> leaves;
  for (Index g : cut.incorporated) {
    leaves.clear();
    m.youngest_faces(g, leaves);
    f.surface.insert(f.surface.end(), leaves.begin(), leaves.end());
    f.incorporated_faces += leaves.size();
  }
  std::vector<Index> new_faces;
  for (const Piece& piece : cut.pieces) add_piece(m, f, piece, new_faces);
  return new_faces;
}

// What snapping can do to a new polyhedron's shell that no volume mesher accepts as the
// boundary of one solid: own both sides of a face (a fin inside it), or use a rib other than
// exactly twice (a pinch: the shell meets itself along the rib).
enum class ShellFlaw { None, WrapsFace, Pinched };

ShellFlaw shell_flaw(const SkeletonMesh& m, Index p) {
  std::vector<OrientedFace> shell;
  m.youngest_shell(p, shell);
  std::vector<Index> ribs;
  for (OrientedFace o : shell) {
    const Face& fc = m.face(face_of(o));
    if (fc.polyhedra[0] == fc.polyhedra[1]) return ShellFlaw::WrapsFace;
    for (int k = 0; k < fc.corner_count(); ++k) ribs.push_back(fc.ribs[k]);
  }
  std::sort(ribs.begin(), ribs.end());
  for (std::size_t i = 0; i < ribs.size();) {
    std::size_t j = i;
    while (j < ribs.size() && ribs[j] == ribs[i]) ++j;
    if (j - i != 2) return ShellFlaw::Pinched;
    i = j;
  }
  return ShellFlaw::None;
}

// The polyhedra on both sides of the new surface (Algorithm 3.1.1), replacing the one cut.
// Each new face must then separate two polyhedra. When snapping left a cut that does not (a
// piece bounded partly by collapsed loops) or that overlaps an existing face, the attempt is
// refused and its snaps declined (snap_backoff.cpp); without snaps to blame, the run is.
void split_polyhedron(SkeletonMesh& m, Fracture& f, Scratch& s, Index P, const std::vector<CutFace>& cfs,
                      const std::vector<Index>& new_faces) {
  const Index coarse = m.polyhedron(P).coarse;
  auto refuse = [&](const std::string& why) {
    if (blame_snaps(m, s, cfs)) throw AttemptRefused{};
    // Without snaps to blame, the attempt is tried again with P broken down to tetrahedra.
    if (s.backoff && !s.backoff->final()) {
      s.backoff->blame_polyhedron(P);
      throw AttemptRefused{};
    }
    fracture_error(f, why);
  };
  std::vector<Index> made;
  for (Index nf : new_faces)
    for (int side = 0; side < 2; ++side) {
      // Sides already claimed by a polyhedron assembled from another new face are skipped.
      if (m.polyhedron_of(oriented(nf, side)) != kNone) continue;
      try {
        made.push_back(m.assemble_polyhedron(oriented(nf, side), coarse, f.index));
      } catch (const kernel::AssertionError& e) {
        refuse(std::string("its surface overlaps an existing face after snapping (") + e.what() + "); lower TolDist");
      }
    }
  for (Index nf : new_faces)
    if (m.face(nf).polyhedra[0] == m.face(nf).polyhedra[1])
      refuse("after snapping, its surface does not separate a polyhedron in coarse element " + std::to_string(coarse) +
             "; lower TolDist or TolAngle");
  // A pinch is refused only while another attempt can avoid it; the last one keeps it (the
  // volume stage meshes such a shell when it can, or names the fracture).
  const bool can_retry = s.backoff && !s.backoff->final();
  for (Index p : made) {
    const ShellFlaw flaw = shell_flaw(m, p);
    if (flaw == ShellFlaw::WrapsFace)
      refuse("after snapping, a polyhedron in coarse element " + std::to_string(coarse) +
             " lies on both sides of one face; lower TolDist or TolAngle");
    if (flaw == ShellFlaw::Pinched && can_retry)
      refuse("after snapping, a polyhedron in coarse element " + std::to_string(coarse) +
             " touches itself along an edge; lower TolDist or TolAngle");
  }
}

// A part of the cut alone would not separate its polyhedron: all of it is left out (a hole).
void leave_out(Fracture& f, Index coarse, const PolyhedronCut& cut) {
  f.warnings.push_back("fracture " + std::to_string(f.index) + ": its sub-polygon in coarse element " +
                       std::to_string(coarse) + " " + cut.failure +
                       " and is left out (lower TolDist or TolAngle to keep it)");
  f.skipped_sub_polygons += cut.pieces.size() + cut.incorporated.size() + 1;
}

}  // namespace

// Thesis 3.2.3 to 3.3.3 over the polyhedra `cut` (their straddling shell ribs are marked in
// s.rib_state, 2 for those to cut): intersection points with TolDist and TolAngle, the faces
// refined, and one sub-polygon per polyhedron, incorporated or triangulated and checked for
// its dihedral angles; then the polyhedra on both sides. Nodes flagged in `on_surface` are
// on the fracture already: a straddling rib ending there is cut at that end. With `retry`,
// a polyhedron whose cut fails the checks is left to the caller to break down; without it,
// such a cut is meshed anyway when it can be, else left out with a warning.
void mesh_cut(SkeletonMesh& m, Fracture& f, Scratch& s, const std::vector<Index>& cut, const InsertionOptions& options,
              const NodeFlags* on_surface, Retry* retry) {
  std::vector<std::vector<CutFace>> cut_faces;
  const std::vector<Index> ribs = collect_cut_faces(m, s, cut, cut_faces);
  const Index first_new_node = conform_to_cut(m, f, s, f.polygon.plane(), ribs, options, on_surface, &s.side);
  // Algorithm 3.3.1, MeshFractureSurface: one sub-polygon per intersected polyhedron.
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const Index P = cut[i];
    const Index coarse = m.polyhedron(P).coarse;
    const std::size_t collapsed_before = f.collapsed_sub_polygons;
    PolyhedronCut pc = cut_sub_polygons(m, f, s, P, cut_faces[i], first_new_node, options);
    if (f.collapsed_sub_polygons > collapsed_before && s.backoff) {
      const std::vector<Point3> targets = snap_targets(m, s, cut_faces[i]);
      s.collapse_targets.insert(s.collapse_targets.end(), targets.begin(), targets.end());
    }
    // An earlier attempt could not split P as it is (snap_backoff.cpp).
    if (pc.failure.empty() && s.backoff && s.backoff->breaks_down(P)) pc.failure = "could not be split as it is";
    const bool sharp = pc.failure.empty() && pc.smallest_dihedral < options.min_dihedral;
    // A cut that fails because of its snaps is tried again without them (the attempt goes
    // on, so that one rollback declines every snap to blame).
    if (!pc.failure.empty() && blame_snaps(m, s, cut_faces[i])) continue;
    // Thesis 3.3.2: revert (nothing of P's cut is added yet), break P down to tetrahedra
    // and retry there, when it can be.
    if (retry && (sharp || !pc.failure.empty()) &&
        plan_retry(m, f, s, P, cut_faces[i], sharp, options, *retry))
      continue;
    if (!pc.failure.empty()) {
      leave_out(f, coarse, pc);
      continue;
    }
    split_polyhedron(m, f, s, P, cut_faces[i], add_to_surface(m, f, pc));
  }
}

}  // namespace dfn::mesher::detail
