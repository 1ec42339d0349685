#!/bin/sh
# Writes the Gmsh- and meshio-made seeds of fuzz/corpus/msh (the dfnkit-made ones come from
# `test_msh "[.corpus]"`). Needs gmsh and Debian's python3 with meshio. Run from anywhere.
set -e
here=$(cd "$(dirname "$0")" && pwd)
out="$here/../../../fuzz/corpus/msh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
# A coarse box with named physical groups, so the seeds stay a few kB.
cat > "$tmp/tiny.geo" <<'GEO'
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Physical Volume("rock", 7) = {1};
Physical Surface("bottom", 3) = {5};
Physical Surface("sides", 4) = {1, 2};
Physical Surface("both", 9) = {1};
Mesh.MeshSizeMin = 1;
Mesh.MeshSizeMax = 1;
GEO
for fmt in msh2 msh41; do
  for geo in "$here/hybrid.geo" "$tmp/tiny.geo"; do
    name=$(basename "$geo" .geo)
    gmsh -3 -v 0 "$geo" -format $fmt -o "$out/gmsh_${name}_${fmt}_ascii.msh"
    gmsh -3 -v 0 "$geo" -format $fmt -bin -o "$out/gmsh_${name}_${fmt}_bin.msh"
  done
done
for fmt in gmsh22 gmsh; do
  for mode in ascii binary; do
    /usr/bin/python3 "$here/meshio_write.py" "$out/gmsh_tiny_msh41_ascii.msh" \
      "$out/meshio_${fmt}_${mode}.msh" $fmt $mode
  done
done
cp "$here/../dfnmesh/examples/flemisch_benchmark/fl_case4_coarse.msh" \
  "$out/fl_case4_coarse.msh"
chmod 644 "$out"/*.msh
