#!/usr/bin/env bash
# Records what a dfnconvert binary writes on a fixed set of cases, so that a restructuring
# can show it writes the same meshes (not a test: it needs two builds to compare).
#
#   bash bench/same_meshes.sh DFNCONVERT OUTDIR      # writes OUTDIR/summary.txt
#   diff OLD/summary.txt NEW/summary.txt              # empty: same counts, groups and bytes
#
# Cases: the Berre et al. 2021 cases (tests/data/berre2021/csv) in hexahedral boxes, extended
# and recovered; thesis Table 4.1 at n = 64 (extended) and Table 4.2 at m = 28 (84 truncated
# squares); the Appendix A example. Each line: case, nodes, tetrahedra, groups, md5 of the
# binary .msh 4.1 and wall seconds (the seconds differ from run to run; compare the rest).
set -euo pipefail
exe=$(realpath "$1")
out=$(realpath -m "$2")
cd "$(dirname "$0")/.."
mkdir -p "$out"
data=tests/data/berre2021/csv
: >"$out/summary.txt"

run() {  # name, then dfnconvert mesh arguments
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$exe" mesh "$@" -o "$out/$name.msh" --binary --stats "$out/$name.json" >/dev/null 2>"$out/$name.err"
  t1=$(date +%s.%N)
  python3 - "$out/$name.json" "$out/$name.msh" "$name" "$(echo "$t1 - $t0" | bc)" >>"$out/summary.txt" <<'PY'
import hashlib, json, sys
s = json.load(open(sys.argv[1]))
c = s["counts"]
md5 = hashlib.md5(open(sys.argv[2], "rb").read()).hexdigest()
print(sys.argv[3], "nodes", c["nodes"], "tetrahedra", c["tetrahedra"],
      "fracture_triangles", c.get("fracture_triangles"), "intersection_edges", c.get("intersection_edges"),
      "md5", md5, "seconds", sys.argv[4])
PY
}

for limit in extended recovered; do
  run "case1_$limit" --box 0,0,0,100,100,100 --cells 5,5,5 --fractures $data/case1.csv --limit $limit
  run "case2_$limit" --box 0,0,0,1,1,1 --cells 8,8,8 --fractures $data/case2.csv --limit $limit
  run "case3_$limit" --box 0,0,0,1,2.25,1 --cells 8,18,8 --fractures $data/case3.csv --limit $limit
  run "case4_$limit" --box -500,100,-100,350,1500,500 --cells 20,20,20 --fractures $data/case4.csv --limit $limit
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%s\n' "-1,-1,-1,1,1,1" "1.05,1.15,-1.2,-1.1,1.05,1.05,1.05,-1.2,1.15" >"$tmp/t41.csv"
run table41_n64 --box -1,-1,-1,1,1,1 --cells 64,64,64 --fractures "$tmp/t41.csv" --limit extended
python3 bench/table42_csv.py 28 >"$tmp/t42.csv"
run table42_m28 --box 0,0,0,1,1,1 --cells 3,3,3 --fractures "$tmp/t42.csv" --limit truncated
"$exe" mesh examples/appendix_a.json -o "$out/appendix_a.msh" --binary --stats "$out/appendix_a.json" >/dev/null 2>&1
python3 -c "
import hashlib,json,sys
s=json.load(open('$out/appendix_a.json'));c=s['counts']
print('appendix_a nodes',c['nodes'],'tetrahedra',c['tetrahedra'],'md5',hashlib.md5(open('$out/appendix_a.msh','rb').read()).hexdigest())" >>"$out/summary.txt"
cat "$out/summary.txt"
