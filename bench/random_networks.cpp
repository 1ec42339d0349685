// A survey of the mesher on random networks with large tolerances (not a timing benchmark):
// random boxes of every cell type (1 to 3 cells per axis), 1 to 3 random convex polygons of
// every limit, TolDist in {1e-4, 0.02, 0.05, 0.1} and TolAngle in {0, 0.05}. For each network
// it records whether the run was refused (an error naming a fracture), how many sub-polygons
// were left out (holes, with a warning), how many polyhedra were broken down to tetrahedra
// (thesis 3.3.2), and whether the output passes the two-scale check with the run's
// tolerances. Deterministic for a given seed.
//
//   random_networks RUNS MIN_DIHEDRAL SEED [-v]
//
// MIN_DIHEDRAL is TwoScaleOptions::min_dihedral in radians (negative: never retry).
// The figures of the mesher issue are in docs/mesher.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "dfnkit/io/box.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/two_scale_mesh.h"

using namespace dfn;
using kernel::Point3;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: random_networks RUNS MIN_DIHEDRAL SEED [-v]\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  const double min_dihedral = std::atof(argv[2]);
  const unsigned seed = unsigned(std::atoi(argv[3]));
  const bool verbose = argc > 4 && std::string(argv[4]) == "-v";
  std::size_t holes = 0, networks_with_holes = 0, retried = 0, for_angle = 0, refused = 0, invalid = 0;
  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(seed * 7919 + unsigned(run));
    std::uniform_real_distribution<double> U(0, 1);
    io::BoxSpec spec;
    spec.min = {0, 0, 0};
    spec.max = {1, 1, 1};
    const io::CellType types[] = {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism,
                                  io::CellType::Pyramid};
    spec.type = types[rng() % 4];
    spec.cells = {int(1 + rng() % 3), int(1 + rng() % 3), int(1 + rng() % 3)};
    const io::Mesh coarse = io::generate_box(spec);
    io::FractureList list;
    const int nf = 1 + int(rng() % 3);
    for (int k = 0; k < nf; ++k) {
      const Point3 c{U(rng), U(rng), U(rng)};
      const Point3 n{U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5};
      const Point3 a = std::abs(n.x) < 0.5 ? Point3{1, 0, 0} : Point3{0, 1, 0};
      Point3 u = kernel::cross_inexact(n, a);
      const double lu = kernel::norm_inexact(u);
      u = {u.x / lu, u.y / lu, u.z / lu};
      Point3 v = kernel::cross_inexact(n, u);
      const double lv = kernel::norm_inexact(v);
      v = {v.x / lv, v.y / lv, v.z / lv};
      const double r = 0.2 + U(rng);
      io::FractureSpec s;
      s.index = k;
      s.material_id = 100 + k;
      const int lim = int(rng() % 3);
      s.limit = lim == 0 ? io::FractureLimit::Extended : lim == 1 ? io::FractureLimit::Recovered : io::FractureLimit::Truncated;
      const int corners = 3 + int(rng() % 4);
      for (int j = 0; j < corners; ++j) {
        const double t = 2 * M_PI * j / corners + 0.3 * U(rng);
        s.corners.push_back({c.x + r * (std::cos(t) * u.x + std::sin(t) * v.x),
                             c.y + r * (std::cos(t) * u.y + std::sin(t) * v.y),
                             c.z + r * (std::cos(t) * u.z + std::sin(t) * v.z)});
      }
      list.fractures.push_back(s);
    }
    mesher::TwoScaleOptions o;
    const double tol_dists[] = {1e-4, 0.02, 0.05, 0.1};
    o.tol_dist = tol_dists[rng() % 4];
    o.tol_angle = (rng() % 2) ? 0.0 : 0.05;
    o.min_dihedral = min_dihedral;
    try {
      const auto res = mesher::build_two_scale_mesh(coarse, list, o);
      std::size_t h = 0;
      for (const auto& w : res.stats.warnings) h += w.find("is left out (lower") != std::string::npos;
      holes += h;
      networks_with_holes += h > 0;
      for (const auto& f : res.stats.fractures) {
        retried += f.retried_polyhedra;
        for_angle += f.retried_for_angle;
      }
      io::TwoScaleCheckOptions co;
      co.coarse = &coarse;
      co.fractures = &list;
      co.tol_dist = o.tol_dist;
      co.tol_angle = o.tol_angle;
      const auto report = io::check_two_scale_mesh(res.mesh, co);
      if (!report.ok()) {
        ++invalid;
        if (verbose) std::printf("run %d: invalid (TolDist %g, TolAngle %g)\n%s\n", run, o.tol_dist, o.tol_angle,
                                 io::format_report(report).c_str());
      }
    } catch (const kernel::Error& e) {
      ++refused;
      if (verbose) std::printf("run %d: refused: %s\n", run, e.what());
    }
  }
  std::printf("%d networks (seed %u, min_dihedral %g): %zu refused, %zu invalid, %zu holes in %zu networks, "
              "%zu polyhedra broken down to tetrahedra (%zu for a sharp angle)\n",
              runs, seed, min_dihedral, refused, invalid, holes, networks_with_holes, retried, for_angle);
  return 0;
}
