#!/usr/bin/env bash
# The main job on a shipped example: meshes the thesis' Appendix A example (a 4x4x2 box of
# hexahedra and two fractures) into a two-scale tetrahedral mesh, writes out/appendix_a.msh
# (Gmsh 4.1; open it in Gmsh or ParaView) with out/appendix_a_stats.json, and verifies it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target dfnconvert
mkdir -p out
./build/release/apps/dfnconvert/dfnconvert mesh examples/appendix_a.json -o out/appendix_a.msh \
    --stats out/appendix_a_stats.json
./build/release/apps/dfnconvert/dfnconvert check out/appendix_a.msh --fractures examples/appendix_a.json
echo "demo: wrote out/appendix_a.msh and out/appendix_a_stats.json"
