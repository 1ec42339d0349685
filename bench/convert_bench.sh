#!/usr/bin/env bash
# Conversion benchmark (not a test): a box of 1,000,000 hexahedra (100 x 100 x 100 cells, plus
# its 60,000 boundary quadrangles, 1,030,301 nodes; one entity per physical group, as Gmsh
# writes a meshed box: `make_box_msh --entity-per-group`) as .msh 4.1 ASCII and binary, converted to
# .msh 4.1 binary and to VTU by dfnconvert, by `gmsh -0` and by meshio. Prints a markdown
# table of median wall times (and peak memory) with the ratios to dfnkit.
#
#   bench/convert_bench.sh [BUILD_DIR]
#
# BUILD_DIR (default build/bench-release) is configured Release with DFNKIT_CHECKS=OFF and
# only dfnconvert and make_box_msh are built in it (-j1: the machine may be shared).
# Environment: RUNS (default 3) runs per cell of the table; WORK (default
# /tmp/dfnkit-convert-bench) holds the inputs and outputs (about 1 GB); N (default 100) cells
# per axis; SKIP_BUILD=1 uses BUILD_DIR as it is; PYTHON (default /usr/bin/python3, Debian's,
# which has meshio); GMSH (default gmsh).
#
# gmsh has no .vtu writer: its VTU column is its legacy binary .vtk writer (-format vtk -bin).
# meshio writes VTU uncompressed (compression=None; its default is zlib) and binary .msh 4.1;
# its times include starting Python and importing meshio (about 0.3 s).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/bench-release}
runs=${RUNS:-3}
work=${WORK:-/tmp/dfnkit-convert-bench}
n=${N:-100}
python=${PYTHON:-/usr/bin/python3}
gmsh=${GMSH:-gmsh}

if [[ -z ${SKIP_BUILD:-} ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDFNKIT_CHECKS=OFF -DDFNKIT_BUILD_TESTS=OFF \
    -DDFNKIT_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build "$build" --target dfnconvert make_box_msh -j1 >/dev/null
fi
dfnconvert=$build/apps/dfnconvert/dfnconvert
make_box=$build/bench/make_box_msh
for tool in "$dfnconvert" "$make_box"; do
  [[ -x $tool ]] || { echo "convert_bench.sh: $tool not built" >&2; exit 1; }
done
command -v "$gmsh" >/dev/null || { echo "convert_bench.sh: $gmsh not found" >&2; exit 1; }
"$python" -c "import meshio" || { echo "convert_bench.sh: $python has no meshio" >&2; exit 1; }

mkdir -p "$work"
ascii_in=$work/box_ascii.msh
binary_in=$work/box_binary.msh
"$make_box" "$n" "$n" "$n" "$ascii_in" --entity-per-group >/dev/null
"$make_box" "$n" "$n" "$n" "$binary_in" --binary --entity-per-group >/dev/null

# One run: prints "seconds peak_kib" (GNU time), fails the script if the command fails.
measure() {
  /usr/bin/time -o "$work/.time" -f '%e %M' "$@" >/dev/null 2>"$work/.stderr" || {
    echo "convert_bench.sh: failed: $*" >&2; cat "$work/.stderr" >&2; exit 1; }
  cat "$work/.time"
}

# RUNS runs of a command; prints "median_seconds median_peak_mib".
median_of() {
  local times=() mems=() r t m
  for ((r = 0; r < runs; ++r)); do
    read -r t m < <(measure "$@")
    times+=("$t")
    mems+=("$m")
  done
  t=$(printf '%s\n' "${times[@]}" | sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}')
  m=$(printf '%s\n' "${mems[@]}" | sort -g | awk '{v[NR]=$1} END {print int((NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)/1024)}')
  echo "$t $m"
}

meshio_convert() {  # IN OUT: read and write with meshio (binary .msh 4.1, or raw VTU)
  "$python" - "$1" "$2" <<'EOF'
import sys, meshio
src, dst = sys.argv[1], sys.argv[2]
mesh = meshio.read(src)
if dst.endswith(".vtu"):
    meshio.write(dst, mesh, binary=True, compression=None)
else:
    meshio.write(dst, mesh, file_format="gmsh", binary=True)
EOF
}
export -f meshio_convert
export python

echo "load before: $(uptime)"
echo
echo "| conversion | dfnkit (s) | gmsh -0 (s) | meshio (s) | gmsh / dfnkit | meshio / dfnkit | peak MiB dfnkit / gmsh / meshio |"
echo "|---|---:|---:|---:|---:|---:|---|"
for input in ascii binary; do
  in=$work/box_$input.msh
  for output in msh vtu; do
    if [[ $output == msh ]]; then
      read -r d dm < <(median_of "$dfnconvert" convert "$in" "$work/out_dfnkit.msh" --binary)
      read -r g gm < <(median_of "$gmsh" "$in" -0 -format msh41 -bin -o "$work/out_gmsh.msh")
      read -r p pm < <(median_of bash -c 'meshio_convert "$0" "$1"' "$in" "$work/out_meshio.msh")
      label="msh 4.1 $input -> msh 4.1 binary"
    else
      read -r d dm < <(median_of "$dfnconvert" convert "$in" "$work/out_dfnkit.vtu")
      read -r g gm < <(median_of "$gmsh" "$in" -0 -format vtk -bin -o "$work/out_gmsh.vtk")
      read -r p pm < <(median_of bash -c 'meshio_convert "$0" "$1"' "$in" "$work/out_meshio.vtu")
      label="msh 4.1 $input -> VTU (gmsh: legacy .vtk)"
    fi
    awk -v l="$label" -v d="$d" -v g="$g" -v p="$p" -v dm="$dm" -v gm="$gm" -v pm="$pm" \
      'BEGIN {printf "| %s | %.2f | %.2f | %.2f | %.1f | %.1f | %d / %d / %d |\n", l, d, g, p, g/d, p/d, dm, gm, pm}'
  done
done
echo
echo "load after: $(uptime)"
echo "medians of $runs runs; input: ${n}x${n}x${n} hexahedra with boundary quadrangles; files in $work"
rm -f "$work/.time" "$work/.stderr"
ls -l "$work" | awk 'NR > 1 {printf "  %s %s\n", $5, $9}'
