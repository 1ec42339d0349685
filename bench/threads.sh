#!/usr/bin/env bash
# dfnconvert mesh with --threads 1 and --threads 2 (issue 11: at least 1.7x with 2 threads, the
# same bytes): whole runs timed as processes, medians of REPEAT, the stages' wall seconds from
# --stats (of the median run's thread count, last run), and a byte comparison of the outputs.
#
#   bash bench/threads.sh [table41|net1000|all] [REPEAT] [CELLS]
#
# table41: thesis Table 4.1 at n = 100 (one triangle across 100^3 hexahedra of [-1,1]^3,
#          extended limit), written as binary .msh 4.1, as bench/mesher_bench.sh runs it.
# net1000: the 1,000-fracture generated network of issue 11's goals (two families, power-law
#          radii 1-10, in a 40 m box), meshed in CELLS^3 hexahedra of that box (default 40),
#          recovered limit, default tolerances, --allow-partial-fractures.
# Build first: cmake --preset release && cmake --build --preset release --target dfnconvert
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
repeat=${2:-3}
cells=${3:-40}
exe=./build/release/apps/dfnconvert/dfnconvert
[ -x "$exe" ] || { echo "build dfnconvert first (release preset)"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Runs "$@" $repeat times; prints the median wall seconds.
median() {
  local times=()
  for ((r = 0; r < repeat; ++r)); do
    /usr/bin/time -f "%e" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; return 1; }
    times+=("$(cat "$work/time")")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}

# The stages of a stats file: read, skeleton, fractures, intersections, volumes, quality pass,
# output groups, write.
stages() {
  python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))['seconds']
print(' / '.join('%s %.2f' % (k, s[k]) for k in s))" "$1"
}

# One input: $1 its name, then the dfnconvert mesh arguments without -o, --stats, --threads.
compare() {
  local name=$1
  shift
  echo "## $name: $*"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "| threads | median s (of $repeat) | stages of the last run (s) |"
  echo "|---|---|---|"
  local t1=""
  for t in 1 2; do
    local s
    s=$(median "$exe" mesh "$@" --threads $t -o "$work/$name.t$t.msh" --stats "$work/$name.t$t.json")
    echo "| $t | $s | $(stages "$work/$name.t$t.json") |"
    [ -z "$t1" ] && t1=$s || echo "speed-up with 2 threads: $(python3 -c "print('%.2f' % ($t1 / $s))")x"
  done
  if cmp -s "$work/$name.t1.msh" "$work/$name.t2.msh"; then echo "outputs: byte-identical"; else echo "outputs: DIFFER"; fi
  echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
}

if [[ $what == table41 || $what == all ]]; then
  echo "-1,-1,-1,1,1,1" >"$work/t41.csv"   # PorePy domain row
  echo "1.05,1.15,-1.2,-1.1,1.05,1.05,1.05,-1.2,1.15" >>"$work/t41.csv"
  compare table41_n100 --box -1,-1,-1,1,1,1 --cells 100,100,100 --fractures "$work/t41.csv" --limit extended --binary
fi

if [[ $what == net1000 || $what == all ]]; then
  "$exe" generate --domain 0,0,0,40,40,40 --seed 2026 \
    --family kappa=10,trend=30,plunge=20,alpha=2.5,min_radius=1,max_radius=10,count=500 \
    --family alpha=2.5,min_radius=1,max_radius=10,count=500,shape=rectangle,aspect_ratio=0.5 \
    --h 0.1 -o "$work/net1000.csv" >/dev/null 2>&1
  compare "net1000_cells$cells" --box 0,0,0,40,40,40 --cells "$cells,$cells,$cells" --fractures "$work/net1000.csv" \
    --allow-partial-fractures --binary
fi
