// Thesis 3.2 (conforming the skeleton to a fracture) and 3.3 (meshing its surface): the body
// of Algorithm 3.7.1's loop for one fracture. Each step is in a file of its own, declared in
// insertion_steps.h.
#include "dfnkit/mesher/fracture_insertion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/small_fracture.h"
#include "insertion_steps.h"

namespace dfn::mesher {
namespace detail {

[[noreturn]] void fracture_error(const Fracture& f, const std::string& what) {
  throw kernel::InputError("fracture " + std::to_string(f.index) + ": " + what);
}

double min_angle(const Point3& a, const Point3& b, const Point3& c) {
  auto angle = [](const Point3& o, const Point3& p, const Point3& q) {
    const Point3 u = kernel::sub_inexact(p, o), v = kernel::sub_inexact(q, o);
    return std::atan2(kernel::norm_inexact(kernel::cross_inexact(u, v)), kernel::dot_inexact(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

}  // namespace detail

namespace {

// Snapping can still fold the surface onto itself: three faces on one rib (a fin). Refuse
// the attempt (its snaps are declined) or, without snapping, the fracture, rather than
// write a surface that is not a manifold.
void refuse_folds(const SkeletonMesh& m, const Fracture& f, detail::SnapBackoff& backoff) {
  std::vector<Index> used;
  for (Index g : f.surface) {
    const Face& fc = m.face(g);
    for (int k = 0; k < fc.corner_count(); ++k) used.push_back(fc.ribs[k]);
  }
  std::sort(used.begin(), used.end());
  for (std::size_t i = 0; i + 2 < used.size(); ++i)
    if (used[i] == used[i + 2]) {
      if (!backoff.final()) {
        backoff.blame({});
        throw detail::AttemptRefused{};
      }
      const Rib& rb = m.rib(used[i]);
      std::ostringstream where;
      where.precision(17);
      where << "(" << m.node(rb.nodes[0]).x << ", " << m.node(rb.nodes[0]).y << ", " << m.node(rb.nodes[0]).z
            << ") - (" << m.node(rb.nodes[1]).x << ", " << m.node(rb.nodes[1]).y << ", " << m.node(rb.nodes[1]).z
            << ")";
      detail::fracture_error(f, "its surface folds onto itself (three faces on the edge " + where.str() + ")");
    }
}

// One attempt at the fracture, snapping as `backoff` allows.
void insert_once(SkeletonMesh& m, Fracture& f, const InsertionOptions& options, detail::SnapBackoff& backoff,
                 detail::WorkspaceState& ws) {
  const Index first_face = Index(m.face_count()), first_polyhedron = Index(m.polyhedron_count());
  using namespace detail;
  // Thesis 3.2.2-3.2.4 and 3.4: the side of the nodes, the ribs cut (after splitting the
  // quadrilaterals whose corners alternate sides), the polyhedra the surface goes through.
  Scratch& s = ws.scratch;
  s.begin(m, ws.index, &backoff);
  std::vector<Index> in_bounds;
  classify_and_find_cut_ribs(m, f, s, in_bounds);
  // A fracture that crosses no rib (thesis chapter 5): the polyhedra it lies in, whole.
  const std::vector<Index> cut =
      in_bounds.empty() ? small_fracture_polyhedra(m, f, s) : select_intersected_polyhedra(m, f, s, in_bounds);
  if (cut.empty() && f.no_rib_crossing) return;  // left out, with a warning
  f.cut_polyhedra = cut.size();
  // Thesis 3.2.5-3.3.3: intersection points, refined faces, sub-polygons, the polyhedra
  // split; those whose cut fails are broken down to tetrahedra and meshed again (3.3.2).
  Retry retry;
  mesh_cut(m, f, s, cut, options, nullptr, options.min_dihedral >= 0 ? &retry : nullptr);
  // A refused attempt is rolled back: the retry would be wasted.
  if (backoff.failed()) return;
  if (!retry.polyhedra.empty()) retry_in_tetrahedra(m, f, retry, options, ws);
  // Limits, second part (thesis 3.4).
  if (f.limit == FractureLimit::Recovered) recover_boundaries(m, f, s, options);
  // A face incorporated from both of its sides is listed twice (the surface faces are all
  // youngest here).
  std::sort(f.surface.begin(), f.surface.end());
  f.surface.erase(std::unique(f.surface.begin(), f.surface.end()), f.surface.end());
  // Snapping left no surface at all (a fracture thin against the tolerances: its
  // sub-polygons collapsed, or the recovery cut everything away): tried again with the
  // snaps of the collapsed cuts declined, then without snapping, rather than lose it.
  if (f.surface.empty() && !cut.empty() && !backoff.exact() && !backoff.final()) {
    backoff.blame(s.collapse_targets);
    return;
  }
  refuse_folds(m, f, backoff);
  detail::refuse_overlaps(m, f, first_face, first_polyhedron, backoff);
}

// Attempts in a transaction before the final one: each declines a snap target or breaks a
// polyhedron down that the previous one did not (SnapBackoff::next_attempt), and this bounds
// the work per fracture to that many insertions plus one.
constexpr int kMaxAttempts = 12;

}  // namespace

InsertionWorkspace::InsertionWorkspace(const SkeletonMesh& mesh)
    : state_(std::make_unique<detail::WorkspaceState>(mesh)) {}
InsertionWorkspace::~InsertionWorkspace() = default;
InsertionWorkspace::InsertionWorkspace(InsertionWorkspace&&) noexcept = default;
InsertionWorkspace& InsertionWorkspace::operator=(InsertionWorkspace&&) noexcept = default;

void insert_fracture(SkeletonMesh& m, Fracture& f, const InsertionOptions& options) {
  InsertionWorkspace workspace(m);
  insert_fracture(m, f, options, workspace);
}

void insert_fracture(SkeletonMesh& m, Fracture& f, const InsertionOptions& options, InsertionWorkspace& workspace) {
  detail::WorkspaceState& ws = workspace.state();
  if (ws.mesh != &m) throw kernel::InputError("insert_fracture: the workspace was built over another mesh");
  detail::SnapBackoff backoff;
  InsertionOptions exact = options;
  exact.tol_dist = 0;
  exact.tol_angle = 0;
  const bool snapping = options.tol_dist > 0 || options.tol_angle > 0;
  if (!snapping) backoff.next_attempt(false);  // no snaps to decline: exact from the start
  const Fracture start = f;
  for (int attempt = 1;; ++attempt) {
    const InsertionOptions& o = backoff.exact() ? exact : options;
    if (backoff.final()) {
      insert_once(m, f, o, backoff, ws);
      break;
    }
    m.begin_transaction();
    ws.index.begin_transaction();
    try {
      insert_once(m, f, o, backoff, ws);
    } catch (const detail::AttemptRefused&) {
    } catch (const kernel::Error&) {
      backoff.blame({});  // e.g. two faces overlapping around a rib: snapping is suspect
    }
    if (!backoff.failed()) {
      m.commit();
      ws.index.commit();
      break;
    }
    m.rollback();
    ws.index.rollback(m);
    f = start;
    f.snap_attempts = std::size_t(attempt);
    backoff.next_attempt(attempt >= kMaxAttempts);
  }
  f.declined_snaps = backoff.declined_count();
  f.snapping_abandoned = snapping && backoff.exact();
}

}  // namespace dfn::mesher
