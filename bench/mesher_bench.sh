#!/usr/bin/env bash
# Mesher benchmarks of the mesher issue (not tests): whole runs of `dfnconvert mesh`, from
# box generation to the written binary .msh 4.1 (volume meshing included), timed as
# processes; medians of REPEAT runs and peak memory (GNU time's maximum resident set size).
#
#   bash bench/mesher_bench.sh [table41|table42|case4|all] [REPEAT]
#
# table41: thesis Table 4.1, one triangle (1.05,1.15,-1.2) (-1.1,1.05,1.05) (1.05,-1.2,1.15)
#          across n^3 hexahedra of [-1,1]^3, n = 2, 4, 8, 16, 32, 64, 100.
# table42: thesis Table 4.2, m = 1, 3, 5, ..., 27 axis-parallel squares per axis at (j+1/2)/m
#          of the unit cube, each slightly larger than the cube, truncated, in a 3x3x3 box;
#          then m = 28 (84 fractures: the issue's goal is under 5 s at 84).
# case4:   Berre et al. case 4 with the thesis' own input (fl_case4.json: PreRefine 1, 52
#          fractures; its repeated index renumbered).
# Build first: cmake --preset release && cmake --build --preset release --target dfnconvert
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
repeat=${2:-3}
exe=./build/release/apps/dfnconvert/dfnconvert
[ -x "$exe" ] || { echo "build dfnconvert first (release preset)"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Runs "$@" $repeat times; prints "median_seconds peak_MiB".
measure() {
  local times=() mem=0
  for ((r = 0; r < repeat; ++r)); do
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; return 1; }
    read -r t m <"$work/time"
    times+=("$t")
    (( m > mem )) && mem=$m
  done
  local median
  median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  echo "$median $((mem / 1024))"
}

if [[ $what == table41 || $what == all ]]; then
  echo "-1,-1,-1,1,1,1" >"$work/t41.csv"   # PorePy domain row
  echo "1.05,1.15,-1.2,-1.1,1.05,1.05,1.05,-1.2,1.15" >>"$work/t41.csv"
  echo "## Table 4.1: one triangle in n^3 hexahedra (extended limit), whole run"
  echo "| n | hexahedra | tetrahedra | median s | peak MiB |"
  echo "|---|---|---|---|---|"
  for n in 2 4 8 16 32 64 100; do
    out=$(measure "$exe" mesh --box -1,-1,-1,1,1,1 --cells $n,$n,$n --fractures "$work/t41.csv" --limit extended \
      -o "$work/t41.msh" --binary --stats "$work/t41.json")
    tets=$(python3 -c "import json;print(json.load(open('$work/t41.json'))['counts']['tetrahedra'])")
    echo "| $n | $((n * n * n)) | $tets | ${out% *} | ${out#* } |"
  done
fi

if [[ $what == table42 || $what == all ]]; then
  echo "## Table 4.2: 3m axis-parallel squares in a 3x3x3 box of the unit cube (truncated), whole run"
  echo "| m | fractures | tetrahedra | median s | peak MiB |"
  echo "|---|---|---|---|---|"
  for m in 1 3 5 7 9 11 13 15 17 19 21 23 25 27 28; do
    python3 bench/table42_csv.py "$m" >"$work/t42.csv"
    out=$(measure "$exe" mesh --box 0,0,0,1,1,1 --cells 3,3,3 --fractures "$work/t42.csv" --limit truncated \
      -o "$work/t42.msh" --binary --stats "$work/t42.json")
    tets=$(python3 -c "import json;print(json.load(open('$work/t42.json'))['counts']['tetrahedra'])")
    echo "| $m | $((3 * m)) | $tets | ${out% *} | ${out#* } |"
  done
fi

if [[ $what == case4 || $what == all ]]; then
  cfg=tests/data/dfnmesh/examples/flemisch_benchmark/fl_case4.json
  echo "## Berre case 4, fl_case4.json (PreRefine 1, 52 fractures), whole run"
  # 14 of its truncated fractures cover no coarse cell and get no surface, as in the original
  # tool: --allow-empty-fractures keeps the run the same as before that became an error.
  out=$(measure "$exe" mesh "$cfg" --renumber-duplicates --allow-empty-fractures -o "$work/c4.msh" --binary --stats "$work/c4.json")
  tets=$(python3 -c "import json;print(json.load(open('$work/c4.json'))['counts']['tetrahedra'])")
  echo "| tetrahedra $tets | median ${out% *} s | peak ${out#* } MiB |"
fi
