#!/usr/bin/env bash
# The quality pass (docs/mesher.md) on the issue's cases: gamma min and mean, and the share of
# tetrahedra below 0.1, before and after the pass (the stats' quality_pass block), its
# seconds, and the whole run's wall seconds with the pass on and off (medians of REPEAT).
#
#   bash bench/quality_pass.sh [REPEAT]        # build/release first
#
# Cases: Berre et al. case 3 (8x18x8 hexahedra, TolDist 0.0022, TolAngle 0.012) and case 4
# (10x10x10 over the csv's extent, TolDist 5, TolAngle 0.1: with the thesis' 0.2618 the
# insertion itself still fails in every grid tried, before the pass), thesis Table 4.2 at
# m = 28 (84 truncated squares, 3x3x3) and Table 4.1 at n = 100 (extended). A run that fails
# prints its message instead of figures.
set -euo pipefail
cd "$(dirname "$0")/.."
repeat=${1:-3}
exe=./build/release/apps/dfnconvert/dfnconvert
[ -x "$exe" ] || { echo "build dfnconvert first (release preset)"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
data=tests/data/berre2021/csv
python3 bench/table42_csv.py 28 >"$work/t42.csv"
printf '%s\n' "-1,-1,-1,1,1,1" "1.05,1.15,-1.2,-1.1,1.05,1.05,1.05,-1.2,1.15" >"$work/t41.csv"

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

run() {  # name, then dfnconvert mesh arguments
  local name=$1
  shift
  local on=() off=()
  if ! "$exe" mesh "$@" -o "$work/o.msh" --binary >/dev/null 2>"$work/err"; then
    echo "| $name | failed: $(tail -1 "$work/err" | cut -c1-160) | | | | | | | |"
    return 0
  fi
  for ((r = 0; r < repeat; ++r)); do
    /usr/bin/time -f "%e" -o "$work/t" "$exe" mesh "$@" -o "$work/o.msh" --binary --stats "$work/s.json" >/dev/null 2>&1
    on+=("$(cat "$work/t")")
    /usr/bin/time -f "%e" -o "$work/t" "$exe" mesh "$@" --no-optimize -o "$work/o.msh" --binary >/dev/null 2>&1
    off+=("$(cat "$work/t")")
  done
  python3 - "$work/s.json" "$name" "$(printf '%s\n' "${off[@]}" | median)" "$(printf '%s\n' "${on[@]}" | median)" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
q = s["quality_pass"]
b, a = q["before"], q["after"]
tets = s["counts"]["tetrahedra"]
ops = ", ".join(f"{k} {v['accepted']}/{v['accepted'] + v['rejected']}" for k, v in q["operations"].items())
print(f"| {sys.argv[2]} | {tets} | {b['min']:.3g} / {b['mean']:.3f} | {a['min']:.3g} / {a['mean']:.3f} | "
      f"{b['below_0.1']} | {a['below_0.1']} ({100.0 * a['below_0.1'] / tets:.2f} %) | {q['seconds']:.2f} | "
      f"{sys.argv[3]} | {sys.argv[4]} |")
print(f"|  | operations accepted/tried: {ops} | | | | | | | |")
PY
}

echo "| case | tetrahedra after | gamma min / mean before | after | below 0.1 before | after | pass s | run s off | run s on |"
echo "|---|---|---|---|---|---|---|---|---|"
run "Berre case 3, 8x18x8" --box 0,0,0,1,2.25,1 --cells 8,18,8 --fractures $data/case3.csv --tol-dist 0.0022 --tol-angle 0.012
run "Berre case 4, 10^3, TolAngle 0.1" --box -500,100,-100,350,1500,500 --cells 10,10,10 --fractures $data/case4.csv --tol-dist 5 --tol-angle 0.1
run "Berre case 4, 10^3, TolAngle 0.2618" --box -500,100,-100,350,1500,500 --cells 10,10,10 --fractures $data/case4.csv --tol-dist 5 --tol-angle 0.2618
run "Table 4.2, m = 28" --box 0,0,0,1,1,1 --cells 3,3,3 --fractures "$work/t42.csv" --limit truncated
run "Table 4.1, n = 100" --box -1,-1,-1,1,1,1 --cells 100,100,100 --fractures "$work/t41.csv" --limit extended
