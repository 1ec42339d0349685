// TetGen 1.5 behind tetrahedralize_shell(). AGPL-3.0-or-later (links TetGen).
// The only translation unit of dfnkit that includes tetgen.h.

#include "dfnkit/tetgen/tetrahedralize_shell.h"

#include <tetgen.h>

#include <algorithm>
#include <charconv>
#include <csetjmp>
#include <csignal>
#include <sys/time.h>
#include <ctime>
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>
#include <cmath>
#include <mutex>
#include <new>
#include <numeric>
#include <sstream>
#include <system_error>
#include <utility>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::tetgen {

namespace {

using kernel::Point3;
using kernel::Sign;
using Tri = std::array<std::int32_t, 3>;
using Tet = std::array<std::int32_t, 4>;

// TetGen 1.5 keeps process-wide mutable state: predicates.cxx's static error bounds and
// static filters, which exactinit() recomputes from every input's bounding box at the start
// of each run (a concurrent run with a smaller box would make this run's orient3d filter
// unsound), and tetgenmesh's static orientation tables, rewritten by inittables() in every
// run. So whole runs are serialized; everything else here runs concurrently.
std::mutex& tetgen_mutex() {
  static std::mutex m;
  return m;
}

std::string point_str(const Point3& p) {
  std::ostringstream os;
  os.precision(17);
  os << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return os.str();
}

std::string tri_str(const Tri& t) {
  std::ostringstream os;
  os << '(' << t[0] << ", " << t[1] << ", " << t[2] << ')';
  return os.str();
}

[[noreturn]] void shell_fail(ShellDefect d, std::int64_t element, const std::string& detail) {
  throw ShellError(d, element, std::string("tetrahedralize_shell: invalid shell: ") +
                                   to_string(d) + ": " + detail);
}

// Shortest round-trip fixed-point text: TetGen's -q parser reads digits and '.' only.
std::string fixed_str(double v) {
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  DFN_ASSERT(r.ec == std::errc(), "fixed-point formatting of a bounded value");
  return std::string(buf, r.ptr);
}

// Shortest round-trip text, possibly with an exponent (TetGen's -a parser reads e, + and -).
std::string general_str(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  DFN_ASSERT(r.ec == std::errc(), "formatting a double");
  return std::string(buf, r.ptr);
}

[[noreturn]] void option_fail(const char* rule, double value) {
  std::string m("tetrahedralize_shell: bad option: ");
  m.append(rule).append(", not ").append(general_str(value));
  throw kernel::InputError(m);
}

// ----------------------------------------------------------------------------------------
// Input validation.

struct HalfEdge {
  std::int32_t lo, hi;  // the edge's end points, lo < hi
  std::int32_t triangle;
  bool forward;  // the triangle traverses it from lo to hi
};

std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void validate_shell(const Shell& shell) {
  const auto& pts = shell.points;
  const auto& tris = shell.triangles;
  if (pts.size() < 4 || tris.size() < 4)
    shell_fail(ShellDefect::TooSmall, -1,
               std::to_string(pts.size()) + " points and " + std::to_string(tris.size()) +
                   " triangles; a closed shell needs at least 4 of each");
  if (pts.size() > std::size_t(INT32_MAX / 4) || tris.size() > std::size_t(INT32_MAX / 4))
    shell_fail(ShellDefect::TooSmall, -1, "too many points or triangles for 32-bit indices");
  const auto n = std::int32_t(pts.size());

  for (std::int32_t i = 0; i < n; ++i)
    if (!kernel::is_finite(pts[i]))
      shell_fail(ShellDefect::NonFinitePoint, i,
                 "point " + std::to_string(i) + " is " + point_str(pts[i]));

  {  // Equal points, exactly: sort by coordinates and compare neighbours.
    std::vector<std::int32_t> order(pts.size());
    std::iota(order.begin(), order.end(), 0);
    auto less = [&](std::int32_t a, std::int32_t b) {
      const Point3 &p = pts[a], &q = pts[b];
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      return p.z < q.z;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t k = 1; k < order.size(); ++k)
      if (pts[order[k - 1]] == pts[order[k]]) {
        const auto a = std::min(order[k - 1], order[k]), b = std::max(order[k - 1], order[k]);
        shell_fail(ShellDefect::DuplicatePoint, b,
                   "points " + std::to_string(a) + " and " + std::to_string(b) + " are both " +
                       point_str(pts[a]));
      }
  }

  std::vector<char> used(pts.size(), 0);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] < 0 || tri[k] >= n)
        shell_fail(ShellDefect::IndexOutOfRange, std::int64_t(t),
                   "triangle " + std::to_string(t) + " " + tri_str(tri) + " names point " +
                       std::to_string(tri[k]) + ", but there are " + std::to_string(n) +
                       " points");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      shell_fail(ShellDefect::RepeatedIndex, std::int64_t(t),
                 "triangle " + std::to_string(t) + " " + tri_str(tri) + " repeats a point");
    if (kernel::are_collinear(pts[tri[0]], pts[tri[1]], pts[tri[2]]))
      shell_fail(ShellDefect::DegenerateTriangle, std::int64_t(t),
                 "triangle " + std::to_string(t) + " " + tri_str(tri) +
                     " has collinear corners " + point_str(pts[tri[0]]) + ", " +
                     point_str(pts[tri[1]]) + ", " + point_str(pts[tri[2]]));
    used[tri[0]] = used[tri[1]] = used[tri[2]] = 1;
  }
  for (std::int32_t i = 0; i < n; ++i)
    if (!used[i])
      shell_fail(ShellDefect::UnusedPoint, i,
                 "point " + std::to_string(i) + " " + point_str(pts[i]) +
                     " is a corner of no triangle");

  // Every edge in exactly two triangles, traversed in opposite directions.
  std::vector<HalfEdge> edges;
  edges.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), std::int32_t(t), a < b});
    }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& e, const HalfEdge& f) {
    if (e.lo != f.lo) return e.lo < f.lo;
    if (e.hi != f.hi) return e.hi < f.hi;
    return e.triangle < f.triangle;
  });
  std::vector<std::int32_t> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t k = 0; k < edges.size();) {
    std::size_t m = k + 1;
    while (m < edges.size() && edges[m].lo == edges[k].lo && edges[m].hi == edges[k].hi) ++m;
    const HalfEdge& e = edges[k];
    const std::string edge = "edge (" + std::to_string(e.lo) + ", " + std::to_string(e.hi) + ")";
    if (m - k == 1)
      shell_fail(ShellDefect::OpenEdge, e.triangle,
                 edge + " belongs to triangle " + std::to_string(e.triangle) +
                     " only: the shell is not closed");
    if (m - k > 2)
      shell_fail(ShellDefect::NonManifoldEdge, e.triangle,
                 edge + " belongs to " + std::to_string(m - k) + " triangles (" +
                     std::to_string(edges[k].triangle) + ", " +
                     std::to_string(edges[k + 1].triangle) + ", " +
                     std::to_string(edges[k + 2].triangle) + (m - k > 3 ? ", ..." : "") + ")");
    const HalfEdge& f = edges[k + 1];
    if (e.forward == f.forward)
      shell_fail(ShellDefect::InconsistentOrientation, f.triangle,
                 "triangles " + std::to_string(e.triangle) + " " + tri_str(tris[e.triangle]) +
                     " and " + std::to_string(f.triangle) + " " + tri_str(tris[f.triangle]) +
                     " traverse their common " + edge + " in the same direction");
    parent[find_root(parent, e.triangle)] = find_root(parent, f.triangle);
    k = m;
  }
  {  // Not flat: some point off the plane of triangle 0 (which is not degenerate).
    const Tri& t = tris[0];
    bool flat = true;
    for (std::int32_t i = 0; i < n && flat; ++i)
      flat = kernel::orient3d(pts[t[0]], pts[t[1]], pts[t[2]], pts[i]) == Sign::Zero;
    if (flat)
      shell_fail(ShellDefect::Flat, -1, "all points lie on the plane of triangle 0: no volume");
  }
  const std::int32_t root = find_root(parent, 0);
  for (std::size_t t = 1; t < tris.size(); ++t)
    if (find_root(parent, std::int32_t(t)) != root)
      shell_fail(ShellDefect::Disconnected, std::int64_t(t),
                 "triangle " + std::to_string(t) +
                     " is not edge-connected to triangle 0 (several bodies, or a cavity, "
                     "are not supported)");
}

// ----------------------------------------------------------------------------------------
// TetGen.

std::string tetgen_code_message(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error (TetGen reports a bug, or the shell is too degenerate)";
    case 3: return "a self-intersection was detected: the shell's triangles intersect";
    case 4:
      return "a very small input feature was detected (below TetGen's relative tolerance "
             "1e-8): nearly coincident points or nearly flat features";
    case 5: return "two very close input facets were detected";
    case 10: return "input error";
    default: return "unknown error";
  }
}

[[noreturn]] void tetgen_fail(int code, const std::string& detail) {
  throw TetgenError(code, "tetrahedralize_shell: " + detail);
}

// TetGen 1.5.0's tetrahedralize() cannot fail safely: terminatetetgen() frees the mesh's
// memory (leaving its pointers dangling) and throws, and the unwinding runs ~tetgenmesh,
// which frees everything again and crashes. So the steps tetrahedralize() takes for our
// switches (-p -Y, optionally -q/-a; no -r, -m, -d, -R, -i, -o2) are taken here, in the
// same order, on a heap tetgenmesh that release_after_failure() can defuse.
void run_tetgen_steps(tetgenmesh& m, tetgenbehavior& b, tetgenio* in, tetgenio* out) {
  DFN_ASSERT(b.plc && b.nobisect && !b.refine && !b.metric && !b.diagnose && !b.coarsen &&
                 !b.insertaddpoints && b.order == 1,
             "run_tetgen_steps follows tetrahedralize() for -pY[q][a] only");
  m.b = &b;
  m.in = in;
  m.addin = nullptr;
  m.initializepools();
  m.transfernodes();
  exactinit(b.verbose, b.noexact, b.nostaticfilter, m.xmax - m.xmin, m.ymax - m.ymin,
            m.zmax - m.zmin);
  clock_t ts = 0;  // TetGen's timing out-parameter
  m.incrementaldelaunay(ts);
  m.meshsurface();
  m.recoverboundary(ts);
  m.carveholes();
  if (m.subvertstack->objects > 0l) m.suppresssteinerpoints();
  m.recoverdelaunay();
  if (b.quality) m.delaunayrefinement();
  if (b.optlevel > 0) m.optimizemesh();
  if (!b.nojettison && (m.dupverts > 0 || m.unuverts > 0)) m.jettisonnodes();
  out->firstnumber = in->firstnumber;
  out->mesh_dim = in->mesh_dim;
  m.outnodes(out);
  if (m.tetrahedrons->items > 0l) m.outelements(out);
}

// After terminatetetgen() the mesh's pools are freed but its pointers still point at
// them: clear every pointer freememory() would delete, then delete the (now empty) mesh.
// (When TetGen threw without freeing, e.g. out of memory in a pool, this leaks the pools
// instead of crashing.)
void release_after_failure(tetgenmesh* m) {
  m->bgm = nullptr;
  m->points = m->tetrahedrons = m->subfaces = m->subsegs = nullptr;
  m->dummypoint = nullptr;
  m->tet2segpool = m->tet2subpool = nullptr;
  m->flippool = nullptr;
  m->unflipqueue = nullptr;
  m->cavetetlist = m->cavebdrylist = m->caveoldtetlist = m->cavetetvertlist = nullptr;
  m->caveshlist = m->caveshbdlist = m->cavesegshlist = m->cavetetshlist = nullptr;
  m->cavetetseglist = m->caveencshlist = m->caveencseglist = nullptr;
  m->subsegstack = m->subfacstack = m->subvertstack = nullptr;
  m->idx2facetlist = nullptr;
  m->facetverticeslist = nullptr;
  m->segmentendpointslist = nullptr;
  m->highordertable = nullptr;
  delete m;
}

// TetGen 1.5 (as Debian builds it) asserts on some degenerate inputs, e.g. in insphere_s()
// and finddirection(), and a failed assert calls abort(). While a run is in progress (under
// the mutex), SIGABRT jumps back to the run instead, which then fails with a TetgenError:
// a clear error instead of a dead process. abort() releases its lock before it raises the
// signal, so later aborts still work. The abandoned mesh cannot be freed safely; it is
// parked in `abandoned()` (reachable, so leak checkers do not report it).
// The same way out serves two more failures of TetGen 1.5 seen on degenerate shells: a loop
// that does not end (in recoversegments; a CPU-time limit, SIGVTALRM, bounds every run) and a
// segmentation fault (in recoverboundary) inside its own pools.
// The limit is the CPU time of the calling thread (a POSIX timer on its own clock, whose
// signal goes to that thread), so that other threads' work neither shortens it nor receives
// its signal. A SIGSEGV or SIGABRT of another thread during a run is not TetGen's: the
// handler restores the default action, and the signal, raised again, ends the process as
// it would have.
// CPU time one TetGen run may take: 1 s, and 1 ms more per shell triangle, at most 10 s.
// The shells are one polyhedron each (tens to a few thousand triangles), which TetGen
// meshes in milliseconds; a run this long is stuck (a stuck run cost the full 10 s before,
// on shells of a few dozen triangles).
long tetgen_cpu_microseconds(std::size_t triangles) {
  return long(std::min<std::size_t>(10'000'000, 1'000'000 + 1'000 * triangles));
}
thread_local sigjmp_buf* abort_target = nullptr;
thread_local volatile std::sig_atomic_t abort_signal = 0;
extern "C" void jump_out_of_tetgen(int sig) {
  if (!abort_target) {  // another thread's signal
    if (sig != SIGVTALRM) std::signal(sig, SIG_DFL);
    return;
  }
  abort_signal = sig;
  siglongjmp(*abort_target, 1);
}
std::vector<tetgenmesh*>& abandoned() {
  static std::vector<tetgenmesh*> meshes;
  return meshes;
}

// While it exists, SIGABRT goes to jump_out_of_tetgen, and the process's standard output
// and error go to /dev/null: TetGen prints some diagnoses even with -Q ("Found two segments
// intersect each other"), and the C library prints a failed assertion, which here becomes
// a TetgenError that says so.
class AbortTrap {
 public:
  AbortTrap(sigjmp_buf* target, long cpu_microseconds) {
    std::fflush(stdout);
    std::fflush(stderr);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      saved_out_ = ::dup(STDOUT_FILENO);
      saved_err_ = ::dup(STDERR_FILENO);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
    struct sigaction sa {};
    sa.sa_handler = jump_out_of_tetgen;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGABRT, &sa, &previous_);
    sigaction(SIGSEGV, &sa, &previous_segv_);
    sigaction(SIGVTALRM, &sa, &previous_alarm_);
    abort_signal = 0;
    abort_target = target;
    sigevent ev{};
    ev.sigev_notify = SIGEV_THREAD_ID;
    ev.sigev_signo = SIGVTALRM;
    ev._sigev_un._tid = ::gettid();  // glibc 2.36 names it sigev_notify_thread_id in man pages only
    if (timer_create(CLOCK_THREAD_CPUTIME_ID, &ev, &timer_) == 0) {
      has_timer_ = true;
      itimerspec limit{};
      limit.it_value.tv_sec = cpu_microseconds / 1'000'000;
      limit.it_value.tv_nsec = (cpu_microseconds % 1'000'000) * 1000;
      timer_settime(timer_, 0, &limit, nullptr);
    }
  }
  ~AbortTrap() {
    if (has_timer_) timer_delete(timer_);
    abort_target = nullptr;
    sigaction(SIGVTALRM, &previous_alarm_, nullptr);
    sigaction(SIGSEGV, &previous_segv_, nullptr);
    sigaction(SIGABRT, &previous_, nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    if (saved_out_ >= 0) {
      ::dup2(saved_out_, STDOUT_FILENO);
      ::close(saved_out_);
    }
    if (saved_err_ >= 0) {
      ::dup2(saved_err_, STDERR_FILENO);
      ::close(saved_err_);
    }
  }
  AbortTrap(const AbortTrap&) = delete;
  AbortTrap& operator=(const AbortTrap&) = delete;

 private:
  struct sigaction previous_ {}, previous_segv_ {}, previous_alarm_ {};
  timer_t timer_{};
  bool has_timer_ = false;
  int saved_out_ = -1, saved_err_ = -1;
};

struct TetgenOutput {
  std::vector<Point3> points;
  std::vector<Tet> tets;
};

// Runs TetGen on the validated shell. The input arrays are ours (vectors); tetgenio only
// borrows them, and the guard gives them back before its destructor would delete[] them.
TetgenOutput run_tetgen(const Shell& shell, const std::string& switches) {
  const std::size_t n = shell.points.size(), nt = shell.triangles.size();
  std::vector<REAL> coords(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    coords[3 * i] = shell.points[i].x;
    coords[3 * i + 1] = shell.points[i].y;
    coords[3 * i + 2] = shell.points[i].z;
  }
  std::vector<int> corners(3 * nt);
  std::vector<tetgenio::polygon> polygons(nt);
  std::vector<tetgenio::facet> facets(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) corners[3 * t + k] = shell.triangles[t][k];
    polygons[t].vertexlist = &corners[3 * t];
    polygons[t].numberofvertices = 3;
    facets[t].polygonlist = &polygons[t];
    facets[t].numberofpolygons = 1;
    facets[t].holelist = nullptr;
    facets[t].numberofholes = 0;
  }

  struct Borrowed {
    tetgenio io;
    ~Borrowed() {
      io.pointlist = nullptr;
      io.numberofpoints = 0;
      io.facetlist = nullptr;
      io.numberoffacets = 0;
    }
  } in;
  in.io.firstnumber = 0;
  in.io.numberofpoints = int(n);
  in.io.pointlist = coords.data();
  in.io.numberoffacets = int(nt);
  in.io.facetlist = facets.data();

  tetgenio out;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  {
    const std::lock_guard<std::mutex> lock(tetgen_mutex());
    tetgenbehavior b;
    if (!b.parse_commandline(sw.data()))
      tetgen_fail(10, "TetGen rejected the switches \"" + switches + "\"");
    // TetGen's memory pools allocate their first blocks for 4092 points and 8188 tets (about
    // 1 MB) whatever the input; for the many tiny polyhedra that dominates the run time, so
    // the blocks are sized to the input (pools still grow block by block when needed).
    b.vertexperblock = int(std::clamp<std::size_t>(2 * n + 16, 64, 4092));
    b.tetrahedraperblock = int(std::clamp<std::size_t>(8 * n + 32, 128, 8188));
    b.shellfaceperblock = int(std::clamp<std::size_t>(2 * nt + 16, 64, 4092));
    auto* mesh = new tetgenmesh();
    abandoned().reserve(abandoned().size() + 1);  // no allocation after an abort
    sigjmp_buf target;
    try {
      const AbortTrap trap(&target, tetgen_cpu_microseconds(nt));
      if (sigsetjmp(target, 1) == 0) {
        run_tetgen_steps(*mesh, b, &in.io, &out);
      } else {
        abandoned().push_back(mesh);
        mesh = nullptr;
      }
    } catch (int code) {
      release_after_failure(mesh);
      tetgen_fail(code, "TetGen failed with code " + std::to_string(code) + ": " +
                            tetgen_code_message(code) + " (shell of " + std::to_string(n) +
                            " points, " + std::to_string(nt) + " triangles; switches \"" +
                            switches + "\")");
    } catch (const std::bad_alloc&) {
      release_after_failure(mesh);
      tetgen_fail(1, "TetGen failed: out of memory");
    }
    if (!mesh) {
      const std::string shell_is = "shell of " + std::to_string(n) + " points, " + std::to_string(nt) +
                                   " triangles; switches \"" + switches + "\"";
      if (abort_signal == SIGVTALRM)
        tetgen_fail(12, "TetGen ran past its limit of " + std::to_string(tetgen_cpu_microseconds(nt) / 1000) +
                            " CPU milliseconds (a degenerate " + shell_is + ")");
      if (abort_signal == SIGSEGV)
        tetgen_fail(13, "TetGen crashed (segmentation fault) on a degenerate or self-intersecting " + shell_is);
      tetgen_fail(11, "TetGen stopped on an internal assertion (a degenerate or self-intersecting " + shell_is + ")");
    }
    delete mesh;
  }

  if (out.firstnumber != 0 || out.numberofcorners != 4 || out.pointlist == nullptr ||
      out.numberofpoints < int(n) || (out.numberoftetrahedra > 0 && !out.tetrahedronlist))
    tetgen_fail(0, "TetGen returned an unexpected output layout (firstnumber " +
                       std::to_string(out.firstnumber) + ", " +
                       std::to_string(out.numberofcorners) + " corners, " +
                       std::to_string(out.numberofpoints) + " points for " +
                       std::to_string(n) + " shell points)");
  TetgenOutput result;
  result.points.resize(std::size_t(out.numberofpoints));
  for (std::size_t i = 0; i < result.points.size(); ++i)
    result.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  result.tets.resize(std::size_t(out.numberoftetrahedra));
  for (std::size_t t = 0; t < result.tets.size(); ++t)
    for (int k = 0; k < 4; ++k) result.tets[t][k] = out.tetrahedronlist[4 * t + k];
  return result;
}

// ----------------------------------------------------------------------------------------
// The exact check of TetGen's result.

// An oriented triangle, rotated so that its smallest index comes first (same orientation).
Tri canonical(std::int32_t a, std::int32_t b, std::int32_t c) {
  if (a < b && a < c) return {a, b, c};
  if (b < c) return {b, c, a};
  return {c, a, b};
}
Tri reversed(const Tri& t) { return canonical(t[0], t[2], t[1]); }

// Is p in the closed triangle abc, p and abc coplanar? Exactly, in the projection along an
// axis where abc does not degenerate.
bool in_closed_triangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const Sign s = kernel::orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
    if (s == Sign::Zero) continue;
    const Sign s0 = kernel::orient2d(a[u], a[v], b[u], b[v], p[u], p[v]);
    const Sign s1 = kernel::orient2d(b[u], b[v], c[u], c[v], p[u], p[v]);
    const Sign s2 = kernel::orient2d(c[u], c[v], a[u], a[v], p[u], p[v]);
    return s0 != kernel::opposite(s) && s1 != kernel::opposite(s) && s2 != kernel::opposite(s);
  }
  return false;  // collinear triangle: excluded by validation
}

[[maybe_unused]] bool steiner_points_off_shell(const Shell& shell, const TetMesh& mesh) {
  for (std::size_t i = shell.points.size(); i < mesh.points.size(); ++i)
    for (const Tri& t : shell.triangles) {
      const Point3 &a = shell.points[t[0]], &b = shell.points[t[1]], &c = shell.points[t[2]];
      if (kernel::orient3d(a, b, c, mesh.points[i]) == Sign::Zero &&
          in_closed_triangle(mesh.points[i], a, b, c))
        return false;
    }
  return true;
}

// Turns TetGen's output into a TetMesh and checks it exactly; throws TetgenError(0, ...)
// on the first failure.
TetMesh check_and_build(const Shell& shell, TetgenOutput&& raw) {
  const auto n = std::int32_t(shell.points.size());
  const auto np = std::int32_t(raw.points.size());
  for (std::int32_t i = 0; i < n; ++i)
    if (raw.points[i] != shell.points[i])
      tetgen_fail(0, "TetGen moved or renumbered shell point " + std::to_string(i) + ": " +
                         point_str(shell.points[i]) + " became " + point_str(raw.points[i]));
  if (raw.tets.empty()) tetgen_fail(0, "TetGen returned no tetrahedra");

  // Orientation: TetGen 1.5 writes tets that are negative for its own orient3d, which has the
  // opposite sign of kernel::orient3d, i.e. positive for us. Each tet is still fixed by its
  // own exact sign rather than by trusting that convention.
  std::vector<char> used(std::size_t(np), 0);
  for (std::size_t t = 0; t < raw.tets.size(); ++t) {
    Tet& tet = raw.tets[t];
    for (int k = 0; k < 4; ++k) {
      if (tet[k] < 0 || tet[k] >= np)
        tetgen_fail(0, "TetGen returned tetrahedron " + std::to_string(t) +
                           " with an out-of-range index " + std::to_string(tet[k]));
      used[tet[k]] = 1;
    }
    const Sign s = kernel::orient3d(raw.points[tet[0]], raw.points[tet[1]], raw.points[tet[2]],
                                    raw.points[tet[3]]);
    if (s == Sign::Zero)
      tetgen_fail(0, "TetGen returned a flat tetrahedron " + std::to_string(t) + " (" +
                         std::to_string(tet[0]) + ", " + std::to_string(tet[1]) + ", " +
                         std::to_string(tet[2]) + ", " + std::to_string(tet[3]) + ")");
    if (s == Sign::Negative) std::swap(tet[2], tet[3]);
  }

  // Drop Steiner points no tetrahedron uses (TetGen normally jettisons them itself).
  std::vector<std::int32_t> renumber(std::size_t(np), -1);
  TetMesh mesh;
  mesh.shell_point_count = n;
  mesh.points.reserve(std::size_t(np));
  for (std::int32_t i = 0; i < np; ++i)
    if (i < n || used[i]) {
      if (!kernel::is_finite(raw.points[i]))
        tetgen_fail(0, "TetGen returned a non-finite point " + point_str(raw.points[i]));
      renumber[i] = std::int32_t(mesh.points.size());
      mesh.points.push_back(raw.points[i]);
    }
  for (Tet& tet : raw.tets)
    for (auto& v : tet) v = renumber[v];
  mesh.tets = std::move(raw.tets);

  // Faces: each positively oriented tet (a, b, c, d) has outward faces (a, c, b), (a, b, d),
  // (a, d, c), (b, c, d). An interior face appears once each way; the faces that appear one
  // way only must be exactly the shell's triangles, all outward or all inward.
  std::vector<Tri> faces;
  faces.reserve(4 * mesh.tets.size());
  for (const Tet& t : mesh.tets) {
    faces.push_back(canonical(t[0], t[2], t[1]));
    faces.push_back(canonical(t[0], t[1], t[3]));
    faces.push_back(canonical(t[0], t[3], t[2]));
    faces.push_back(canonical(t[1], t[2], t[3]));
  }
  std::sort(faces.begin(), faces.end());
  if (auto it = std::adjacent_find(faces.begin(), faces.end()); it != faces.end())
    tetgen_fail(0, "TetGen returned overlapping tetrahedra: two of them have the same face " +
                       tri_str(*it) + " on the same side");
  std::vector<Tri> boundary;
  for (const Tri& f : faces)
    if (!std::binary_search(faces.begin(), faces.end(), reversed(f))) boundary.push_back(f);

  std::vector<Tri> outward, inward;
  outward.reserve(shell.triangles.size());
  inward.reserve(shell.triangles.size());
  for (const Tri& t : shell.triangles) {
    outward.push_back(canonical(t[0], t[1], t[2]));
    inward.push_back(canonical(t[0], t[2], t[1]));
  }
  std::sort(outward.begin(), outward.end());
  std::sort(inward.begin(), inward.end());
  if (boundary != outward && boundary != inward) {
    // Name one shell triangle that is not a boundary face (or the other way round), with
    // respect to the shell orientation that matches best.
    const auto& shell_faces =
        std::binary_search(boundary.begin(), boundary.end(), outward.front()) ? outward : inward;
    for (std::size_t t = 0; t < shell.triangles.size(); ++t) {
      const Tri& tri = shell.triangles[t];
      const Tri f = &shell_faces == &outward ? canonical(tri[0], tri[1], tri[2])
                                             : canonical(tri[0], tri[2], tri[1]);
      if (!std::binary_search(boundary.begin(), boundary.end(), f))
        tetgen_fail(0, "TetGen did not keep shell triangle " + std::to_string(t) + " " +
                           tri_str(tri) +
                           " as a boundary face of exactly one tetrahedron (split, flipped, "
                           "or the shell self-intersects)");
    }
    for (const Tri& f : boundary)
      if (!std::binary_search(shell_faces.begin(), shell_faces.end(), f))
        tetgen_fail(0, "TetGen's mesh has a boundary face " + tri_str(f) +
                           " that is not a shell triangle (a hole in the mesh, or a point "
                           "added on the shell)");
    tetgen_fail(0, "TetGen's boundary faces do not match the shell");
  }

  DFN_ASSERT(steiner_points_off_shell(shell, mesh),
             "no Steiner point lies on a shell triangle");
  return mesh;
}

}  // namespace

const char* to_string(ShellDefect d) {
  switch (d) {
    case ShellDefect::TooSmall: return "too small";
    case ShellDefect::NonFinitePoint: return "non-finite point";
    case ShellDefect::DuplicatePoint: return "duplicate point";
    case ShellDefect::UnusedPoint: return "unused point";
    case ShellDefect::IndexOutOfRange: return "index out of range";
    case ShellDefect::RepeatedIndex: return "repeated index";
    case ShellDefect::DegenerateTriangle: return "degenerate triangle";
    case ShellDefect::OpenEdge: return "open edge";
    case ShellDefect::NonManifoldEdge: return "non-manifold edge";
    case ShellDefect::InconsistentOrientation: return "inconsistent orientation";
    case ShellDefect::Disconnected: return "disconnected";
    case ShellDefect::Flat: return "flat";
  }
  return "unknown defect";
}

std::string tetgen_switches(const TetrahedralizeOptions& o) {
  // p: the input is a PLC (our triangles). Y: keep every input facet and segment as given,
  // with no Steiner point on them (boundary recovery adds interior points instead). M: do
  // not merge coplanar neighbouring triangles (merging lets TetGen flip shell edges).
  // z: 0-based indices, so the output keeps the input numbering. Q: quiet.
  std::string s = "pYMzQ";
  const bool quality = o.quality || o.max_volume > 0;
  if (!(o.max_volume >= 0) || !std::isfinite(o.max_volume))
    option_fail("max_volume must be finite and >= 0 (0 = no bound)", o.max_volume);
  if (quality) {
    if (!(o.max_radius_edge_ratio >= 1.0) || !std::isfinite(o.max_radius_edge_ratio))
      option_fail("max_radius_edge_ratio must be finite and >= 1", o.max_radius_edge_ratio);
    if (!(o.min_dihedral_degrees >= 0.0 && o.min_dihedral_degrees < 70.0))
      option_fail("min_dihedral_degrees must be in [0, 70)", o.min_dihedral_degrees);
    s.append("q").append(fixed_str(o.max_radius_edge_ratio));
    s.append("/").append(fixed_str(o.min_dihedral_degrees));
  }
  if (o.max_volume > 0) s.append("a").append(general_str(o.max_volume));
  return s;
}

TetMesh tetrahedralize_shell(const Shell& shell, const TetrahedralizeOptions& options) {
  const std::string switches = tetgen_switches(options);
  validate_shell(shell);
  return check_and_build(shell, run_tetgen(shell, switches));
}

}  // namespace dfn::tetgen
