#pragma once
/// \file tetrahedralize_shell.h
/// Tetrahedral mesh of the interior of one closed triangulated shell, by TetGen 1.5.
///
/// This is the only dfnkit interface to TetGen (AGPL-3.0; see mesher/tetgen/README.md), and
/// it does not include tetgen.h. The mesher calls it once per final polyhedral volume. The
/// shell's triangles are shared with neighbouring polyhedra, so they are kept exactly:
/// every shell triangle is a face of the result, no shell triangle is split and no point is
/// added on the shell. Steiner points are added in the interior only (when the shell cannot
/// be tetrahedralized without them, e.g. Schönhardt's prism, or for quality).
///
/// The result is checked exactly before it is returned (see tetrahedralize_shell), so a
/// TetGen defect surfaces as a TetgenError, never as a bad mesh.
///
/// Thread safety: tetrahedralize_shell may be called from several threads at once. TetGen
/// 1.5 keeps process-wide mutable state (its predicates' static error bounds, which
/// exactinit() recomputes from each input's bounding box, and tetgenmesh's static
/// orientation tables, rewritten by every run), so the TetGen run itself is serialized by
/// one process-wide mutex; input validation, the copy in and out and the exact checks run
/// in parallel. Code outside this adapter must not call TetGen (or its global orient3d,
/// insphere, exactinit) concurrently with it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/point.h"

namespace dfn::tetgen {

/// A closed triangulated surface: the boundary of one polyhedral volume.
///
/// Requirements (checked; a violation throws ShellError): at least 4 points, all finite and
/// pairwise distinct, each used by some triangle; at least 4 triangles, indices in range
/// and distinct within a triangle, no triangle with collinear corners (exactly); every edge
/// shared by exactly two triangles that traverse it in opposite directions (a closed,
/// consistently oriented 2-manifold; outward or inward, either way); edge-connected; not all
/// points on one plane.
/// Not checked before TetGen runs: self-intersection (TetGen reports it, and the exact check
/// of the result rejects anything it lets through).
struct Shell {
  /// Corners of the triangles.
  std::vector<kernel::Point3> points;
  /// Triangles as 0-based indices into `points`.
  std::vector<std::array<std::int32_t, 3>> triangles;
};

/// What TetGen may do beyond the constrained tetrahedralization of the shell.
struct TetrahedralizeOptions {
  /// Refine for quality (TetGen -q): add interior Steiner points until the radius-edge
  /// ratio bound and the dihedral angle bound below hold where TetGen can reach them
  /// (it cannot improve tetrahedra pinned by shell triangles).
  bool quality = false;
  /// Radius-edge ratio bound for `quality`: circumradius / shortest edge. At least 1.
  /// (TetGen's default is 2.0; smaller values may not terminate soon.)
  double max_radius_edge_ratio = 2.0;
  /// Minimum dihedral angle bound for `quality`, in degrees, in [0, 70); 0 = none.
  double min_dihedral_degrees = 0.0;
  /// Maximum tetrahedron volume (TetGen -a), in the shell's length unit cubed; 0 = none.
  /// Setting it also turns `quality` on (TetGen's rule), with the bounds above.
  double max_volume = 0;
};

/// A tetrahedral mesh of a shell's interior.
struct TetMesh {
  /// The shell's points first, in order and bit-identical, then interior Steiner points.
  std::vector<kernel::Point3> points;
  /// Tetrahedra as indices into `points`, each positively oriented by the exact
  /// kernel::orient3d (orient3d(p0, p1, p2, p3) is Positive).
  std::vector<std::array<std::int32_t, 4>> tets;
  /// Number of shell points; points[k] for k >= shell_point_count are Steiner points.
  std::int32_t shell_point_count = 0;
};

/// Why a Shell was rejected.
enum class ShellDefect {
  TooSmall,                 ///< fewer than 4 points or 4 triangles
  NonFinitePoint,           ///< a coordinate is NaN or infinite
  DuplicatePoint,           ///< two points are equal
  UnusedPoint,              ///< a point is a corner of no triangle
  IndexOutOfRange,          ///< a triangle index is negative or >= points.size()
  RepeatedIndex,            ///< a triangle names one point twice
  DegenerateTriangle,       ///< a triangle's corners are collinear (exactly)
  OpenEdge,                 ///< an edge belongs to one triangle only: the shell has a hole
  NonManifoldEdge,          ///< an edge belongs to more than two triangles
  InconsistentOrientation,  ///< two triangles traverse their common edge the same way
  Disconnected,             ///< more than one edge-connected component (e.g. a cavity)
  Flat,                     ///< all points on one plane (exactly): no interior
};

/// Name of a defect, e.g. "open edge".
const char* to_string(ShellDefect d);

/// A Shell that cannot be meshed as given. `what()` names the defect, the triangle or point
/// (0-based) and the values involved.
class ShellError : public kernel::InputError {
 public:
  ShellError(ShellDefect defect, std::int64_t element, const std::string& message)
      : InputError(message), defect_(defect), element_(element) {}
  ShellDefect defect() const { return defect_; }
  /// The triangle (for triangle and edge defects) or point (for point defects) named by
  /// the message; -1 when none.
  std::int64_t element() const { return element_; }

 private:
  ShellDefect defect_;
  std::int64_t element_;
};

/// TetGen failed, or its result failed the exact check. `what()` says what TetGen said or
/// which check failed, and the likely cause (e.g. a self-intersecting shell).
class TetgenError : public kernel::Error {
 public:
  /// Code 0 means TetGen returned but its result failed the exact check.
  TetgenError(int code, const std::string& message) : Error(message), code_(code) {}
  /// TetGen's termination code: 1 out of memory, 2 internal error, 3 self-intersection,
  /// 4 input feature too small for its tolerance, 5 two facets too close, 10 input
  /// error; 11 when TetGen stopped on one of its internal assertions (which would abort the
  /// process: SIGABRT is caught while TetGen runs); 12 when a run went past its CPU-time
  /// limit (1 s plus 1 ms per shell triangle, at most 10 s; SIGVTALRM; TetGen can loop
  /// forever on degenerate shells); 13 when TetGen
  /// crashed (SIGSEGV caught while it runs); 0 when the exact check of the result
  /// failed. While TetGen runs, the process's stdout and stderr go to /dev/null (TetGen
  /// prints some diagnoses even when quiet, and the C library prints failed assertions).
  int code() const { return code_; }

 private:
  int code_;
};

/// The TetGen switches tetrahedralize_shell uses for these options (e.g. "pYMQzJ", then
/// "q2/0" with quality, "a0.5" with a volume bound). For logs and reports.
/// Throws kernel::InputError when an option is out of range (see TetrahedralizeOptions).
std::string tetgen_switches(const TetrahedralizeOptions& options);

/// Tetrahedralizes the interior of `shell`, keeping every shell triangle as a face.
///
/// The result is checked exactly (always, in every build): its first points are the shell's
/// points; every tetrahedron is positively oriented (a tetrahedron TetGen wrote the other
/// way round is reversed); each shell triangle is a face of exactly one tetrahedron, every other face
/// of exactly two, with opposite orientations; no Steiner point is a corner of a shell
/// triangle's face. With all tetrahedra positive these imply that the tetrahedra cover the
/// shell's interior exactly once (for a shell that does not self-intersect). Builds with
/// DFNKIT_CHECKS also check, exactly and point by triangle, that no Steiner point lies on
/// the shell (DFN_ASSERT).
///
/// \throws ShellError when the shell fails its requirements (see Shell).
/// \throws kernel::InputError when an option is out of range.
/// \throws TetgenError when TetGen fails (e.g. the shell self-intersects) or its result
///         fails the check.
TetMesh tetrahedralize_shell(const Shell& shell, const TetrahedralizeOptions& options = {});

}  // namespace dfn::tetgen
