// DEMO of the exact kernel, not the mesher: reads a thesis-style JSON input (PZGenGrid box +
// Fractures), builds the box's grid of hexahedra, and for every fracture classifies the
// nodes (thesis 3.2.2), finds the ribs that cross the fracture polygon exactly and where
// (3.2.3-3.2.4), constructs the crossing points (exact, rounded once) and reports which of
// them TolDist would snap to a rib end (3.2.6). Writes a VTU file for ParaView with the
// hexahedra, the fracture polygons and the crossing points.

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/rib_plane.h"
#include "dfnkit/kernel/segment_polygon.h"

using namespace dfn::kernel;
using json = nlohmann::json;

namespace {

struct Box {
  Point3 min, size;
  std::array<int, 3> cells{};
};

struct Fracture {
  int index;
  FracturePolygon polygon;
};

struct Crossing {
  Point3 point;
  int fracture;
  CrossingKind kind;
  bool snaps;
};

std::array<double, 3> read3(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 3) throw InputError(std::string(what) + ": expected 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Box read_box(const json& grid) {
  Box b;
  if (grid.contains("minX")) {
    auto m = read3(grid.at("minX"), "PZGenGrid.minX");
    auto d = read3(grid.at("Dimensions"), "PZGenGrid.Dimensions");
    b.min = {m[0], m[1], m[2]};
    b.size = {d[0], d[1], d[2]};
  } else {
    auto x0 = read3(grid.at("x0"), "PZGenGrid.x0");
    auto xf = read3(grid.at("xf"), "PZGenGrid.xf");
    b.min = {x0[0], x0[1], x0[2]};
    b.size = {xf[0] - x0[0], xf[1] - x0[1], xf[2] - x0[2]};
  }
  auto n = read3(grid.at("Nels"), "PZGenGrid.Nels");
  for (int a = 0; a < 3; ++a) {
    b.cells[a] = int(n[a]);
    if (b.cells[a] < 1) throw InputError("PZGenGrid.Nels: every count must be >= 1");
  }
  const std::string type = grid.value("MMeshType", "EHexahedral");
  if (type != "EHexahedral")
    std::cerr << "kernel_demo: MMeshType " << type << " shown as hexahedra (demo)\n";
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string input, output = "appendix_a_demo.vtu";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-o") && i + 1 < argc) output = argv[++i];
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << "usage: kernel_demo INPUT.json [-o OUT.vtu]\n"
                   "A demo of dfnkit's exact kernel (not the mesher): classifies the nodes and\n"
                   "ribs of the input's PZGenGrid box against each fracture and writes a VTU.\n";
      return 0;
    } else input = argv[i];
  }
  if (input.empty()) {
    std::cerr << "kernel_demo: missing INPUT.json (see --help)\n";
    return 2;
  }
  try {
    std::ifstream in(input);
    if (!in) throw InputError(input + ": cannot open");
    json cfg;
    try {
      cfg = json::parse(in, nullptr, true, /*ignore_comments=*/true);
    } catch (const json::parse_error& e) {
      throw InputError(input + ": " + e.what());
    }
    const Box box = read_box(cfg.at("PZGenGrid"));
    const double tol_dist = cfg.value("TolDist", 0.0);

    std::vector<Fracture> fractures;
    for (const auto& f : cfg.at("Fractures")) {
      std::vector<Point3> corners;
      for (const auto& c : f.at("Nodes")) {
        auto p = read3(c, "Fractures.Nodes");
        corners.push_back({p[0], p[1], p[2]});
      }
      const int index = f.value("Index", int(fractures.size()));
      try {
        fractures.push_back({index, FracturePolygon(std::move(corners))});
      } catch (const PolygonError& e) {
        throw InputError(input + ": fracture " + std::to_string(index) + ": " + e.what());
      }
    }

    // Grid nodes, numbered i + (nx+1) * (j + (ny+1) * k).
    const int nx = box.cells[0], ny = box.cells[1], nz = box.cells[2];
    auto node_id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
    std::vector<Point3> nodes;
    nodes.reserve(std::size_t(nx + 1) * (ny + 1) * (nz + 1));
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
          nodes.push_back({box.min.x + box.size.x * i / nx, box.min.y + box.size.y * j / ny,
                           box.min.z + box.size.z * k / nz});
    // Ribs: the grid's axis-parallel edges.
    std::vector<std::array<int, 2>> ribs;
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
          if (i < nx) ribs.push_back({node_id(i, j, k), node_id(i + 1, j, k)});
          if (j < ny) ribs.push_back({node_id(i, j, k), node_id(i, j + 1, k)});
          if (k < nz) ribs.push_back({node_id(i, j, k), node_id(i, j, k + 1)});
        }

    std::printf("dfnkit kernel demo (the mesher is not written yet)\n");
    std::printf("input %s: box %dx%dx%d hexahedra, %zu nodes, %zu ribs, TolDist %g\n",
                input.c_str(), nx, ny, nz, nodes.size(), ribs.size(), tol_dist);

    std::vector<std::vector<Side>> sides(fractures.size(), std::vector<Side>(nodes.size()));
    std::vector<Crossing> crossings;
    for (std::size_t f = 0; f < fractures.size(); ++f) {
      const FracturePolygon& poly = fractures[f].polygon;
      poly.plane().classify(nodes.data(), nodes.size(), sides[f].data());
      int above = 0, below = 0, on = 0;
      for (Side s : sides[f]) (s == Side::Above ? above : (s == Side::Below ? below : on))++;
      std::map<CrossingKind, int> kinds;
      int plane_cuts = 0, snapped = 0;
      for (const auto& r : ribs) {
        const Side s0 = sides[f][r[0]], s1 = sides[f][r[1]];
        if (s0 == s1 && s0 != Side::On) continue;
        if (s0 != Side::On && s1 != Side::On) ++plane_cuts;
        const SegmentCrossing c = segment_crosses_polygon(poly, nodes[r[0]], nodes[r[1]], s0, s1);
        ++kinds[c.kind];
        if (!c.meets()) continue;
        Crossing x{{}, int(f), c.kind, false};
        if (c.at == SegmentPart::Inside) {
          x.point = construct_rib_plane_intersection(poly.plane(), nodes[r[0]], nodes[r[1]]);
          const RibSnapQuery q = query_rib_snap(poly.plane(), nodes[r[0]], nodes[r[1]], tol_dist);
          x.snaps = q.source_distance_vs_tol != Comparison::Larger ||
                    q.target_distance_vs_tol != Comparison::Larger;
          snapped += x.snaps;
        } else {
          x.point = c.at == SegmentPart::Source ? nodes[r[0]] : nodes[r[1]];
        }
        crossings.push_back(x);
      }
      std::printf("fracture %d: %zu corners, canonical plane through corners %zu %zu %zu%s\n",
                  fractures[f].index, poly.size(), poly.plane_corners()[0],
                  poly.plane_corners()[1], poly.plane_corners()[2],
                  poly.is_exactly_planar() ? " (all corners exactly on it)" : "");
      std::printf("  nodes: %d above, %d below, %d on the plane\n", above, below, on);
      std::printf("  ribs crossing the plane strictly: %d; meeting the polygon: interior %d, "
                  "on an edge %d, at a corner %d; coplanar ribs %d\n",
                  plane_cuts, kinds[CrossingKind::Interior], kinds[CrossingKind::OnEdge],
                  kinds[CrossingKind::AtCorner], kinds[CrossingKind::Coplanar]);
      std::printf("  crossing points within TolDist of a rib end (would snap): %d\n", snapped);
    }

    // VTU (ASCII): hexahedra, fracture polygons, crossing points.
    std::vector<Point3> points = nodes;
    std::vector<std::vector<int>> cells;
    std::vector<int> types, kind_field, fracture_field;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          cells.push_back({node_id(i, j, k), node_id(i + 1, j, k), node_id(i + 1, j + 1, k),
                           node_id(i, j + 1, k), node_id(i, j, k + 1), node_id(i + 1, j, k + 1),
                           node_id(i + 1, j + 1, k + 1), node_id(i, j + 1, k + 1)});
          types.push_back(12);
          kind_field.push_back(0);
          fracture_field.push_back(-1);
        }
    for (std::size_t f = 0; f < fractures.size(); ++f) {
      std::vector<int> c;
      for (const Point3& p : fractures[f].polygon.corners()) {
        c.push_back(int(points.size()));
        points.push_back(p);
      }
      cells.push_back(c);
      types.push_back(7);
      kind_field.push_back(1);
      fracture_field.push_back(fractures[f].index);
    }
    for (const Crossing& x : crossings) {
      cells.push_back({int(points.size())});
      points.push_back(x.point);
      types.push_back(1);
      kind_field.push_back(x.snaps ? 3 : 2);
      fracture_field.push_back(fractures[x.fracture].index);
    }
    const std::string tmp = output + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out) throw InputError(output + ": cannot write");
      out.precision(17);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
             "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
          << points.size() << "\" NumberOfCells=\"" << cells.size() << "\">\n";
      out << "<PointData>\n";
      for (std::size_t f = 0; f < fractures.size(); ++f) {
        out << "<DataArray type=\"Int8\" Name=\"side_fracture_" << fractures[f].index
            << "\" format=\"ascii\">\n";
        for (std::size_t p = 0; p < points.size(); ++p)
          out << (p < nodes.size() ? to_int(sides[f][p]) : 0) << ' ';
        out << "\n</DataArray>\n";
      }
      out << "</PointData>\n<CellData>\n"
             "<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
      for (int v : kind_field) out << v << ' ';
      out << "\n</DataArray>\n<DataArray type=\"Int32\" Name=\"fracture\" format=\"ascii\">\n";
      for (int v : fracture_field) out << v << ' ';
      out << "\n</DataArray>\n</CellData>\n<Points>\n"
             "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const Point3& p : points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
      out << "</DataArray>\n</Points>\n<Cells>\n"
             "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (const auto& c : cells)
        for (int v : c) out << v << ' ';
      out << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      std::size_t offset = 0;
      for (const auto& c : cells) out << (offset += c.size()) << ' ';
      out << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
      for (int t : types) out << t << ' ';
      out << "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
      if (!out) throw InputError(output + ": write failed");
    }
    if (std::rename(tmp.c_str(), output.c_str()) != 0) throw InputError(output + ": cannot rename");
    std::printf("wrote %s: %zu cells (kind: 0 hexahedron, 1 fracture, 2 crossing point, "
                "3 crossing point within TolDist of a rib end)\n",
                output.c_str(), cells.size());
    return 0;
  } catch (const InputError& e) {
    std::cerr << "kernel_demo: " << e.what() << '\n';
    return 1;
  } catch (const json::exception& e) {
    std::cerr << "kernel_demo: " << input << ": " << e.what() << '\n';
    return 1;
  }
}
