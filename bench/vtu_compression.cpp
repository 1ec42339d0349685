// vtu_compression: time and size of a mesh written as .vtu without compression and with zlib
// at several levels, as legacy .vtk, and the time to read each .vtu back (docs/benchmarks.md,
// "VTU compression"). Not a Google Benchmark program: one pass per way, wall time from
// std::chrono::steady_clock, files written to DIR and removed afterwards.
//
//   vtu_compression MESH DIR [RUNS]
//
// MESH is any mesh dfnkit reads (e.g. bench/make_box_msh 100 100 100 box.msh --binary, or a
// dfnconvert mesh output). RUNS (default 3): the median of RUNS passes is printed.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/vtk_legacy.h"
#include "dfnkit/io/vtu.h"

namespace {

using namespace dfn::io;
using Clock = std::chrono::steady_clock;

double seconds(const std::function<void()>& f) {
  const auto t = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: vtu_compression MESH DIR [RUNS]\n");
    return 2;
  }
  try {
    const std::string dir = argv[2];
    const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
    const Mesh mesh = read_mesh(argv[1]);
    std::printf("%s: %zu nodes, %zu cells; median of %d runs\n\n", argv[1], mesh.node_count(), mesh.cell_count(), runs);
    std::printf("| output | write (s) | read (s) | size (MB) |\n|---|---:|---:|---:|\n");
    struct Way {
      std::string label;
      std::function<void(const std::string&)> write;
      bool readable;
    };
    std::vector<Way> ways;
    auto vtu = [&](VtuEncoding e, VtuCompression c, int level) {
      return [&mesh, e, c, level](const std::string& p) {
        VtuWriteOptions o;
        o.encoding = e;
        o.compression = c;
        o.compression_level = level;
        write_vtu(mesh, p, o);
      };
    };
    ways.push_back({"vtu raw appended, no compression", vtu(VtuEncoding::AppendedRaw, VtuCompression::None, 6), true});
    for (int level : {1, 6, 9})
      ways.push_back({"vtu raw appended, zlib level " + std::to_string(level),
                      vtu(VtuEncoding::AppendedRaw, VtuCompression::Zlib, level), true});
    ways.push_back({"vtu base64, zlib level 6", vtu(VtuEncoding::Base64, VtuCompression::Zlib, 6), true});
    for (bool binary : {true, false})
      ways.push_back({std::string("legacy .vtk ") + (binary ? "BINARY" : "ASCII"),
                      [&mesh, binary](const std::string& p) {
                        VtkLegacyWriteOptions o;
                        o.binary = binary;
                        write_vtk_legacy(mesh, p, o);
                      },
                      false});
    for (std::size_t w = 0; w < ways.size(); ++w) {  // bounded: the ways above
      const std::string path = dir + "/vtu_compression_" + std::to_string(w) + (ways[w].readable ? ".vtu" : ".vtk");
      std::vector<double> wt, rt;
      for (int r = 0; r < runs; ++r) {
        wt.push_back(seconds([&] { ways[w].write(path); }));
        if (ways[w].readable) rt.push_back(seconds([&] { (void)read_vtu(path); }));
      }
      const double mb = double(std::filesystem::file_size(path)) / 1e6;
      if (ways[w].readable)
        std::printf("| %s | %.2f | %.2f | %.1f |\n", ways[w].label.c_str(), median(wt), median(rt), mb);
      else
        std::printf("| %s | %.2f | - | %.1f |\n", ways[w].label.c_str(), median(wt), mb);
      std::filesystem::remove(path);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vtu_compression: %s\n", e.what());
    return 1;
  }
  return 0;
}
