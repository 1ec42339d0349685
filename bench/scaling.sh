#!/usr/bin/env bash
# Cost against output (issue 11's goal "cost grows with the output"): generated networks of
# N fractures (N/2 per family: Fisher-oriented disks and uniformly oriented rectangles, both
# power-law sizes, the issue's 1,000-fracture families) in the same 40^3 box, meshed whole
# at the default tolerances; per N the wall seconds, peak memory (GNU time), the seconds of
# the fracture stage and of the volume stage (--stats), the tetrahedra and the microseconds
# per output tetrahedron. Not a test: timings depend on the machine and its load.
#
#   bash bench/scaling.sh [DFNCONVERT] [N...]      # default: build/release, N = 100 200 500 1000
#
# --allow-partial-fractures: a network with a fracture left partial is still written (and
# counted), so that every N gives a figure; the exit code column says how it went.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=$(realpath "${1:-./build/release/apps/dfnconvert/dfnconvert}")
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(100 200 500 1000)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "N exit wall_s peak_MB fractures_s volumes_s tetrahedra us_per_tet"
for n in "${counts[@]}"; do
  half=$((n / 2))
  "$exe" generate --domain 0,0,0,40,40,40 --seed 2026 \
    --family kappa=10,trend=30,plunge=20,alpha=2.5,min_radius=1,max_radius=10,count=$half \
    --family alpha=2.5,min_radius=1,max_radius=10,count=$half,shape=rectangle,aspect_ratio=0.5 \
    --h 0.1 -o "$work/net$n.csv" >/dev/null
  rc=0
  /usr/bin/time -f "%e %M" -o "$work/time" "$exe" mesh --box 0,0,0,40,40,40 --cells 40,40,40 \
    --fractures "$work/net$n.csv" -o "$work/out$n.msh" --binary --stats "$work/s$n.json" \
    --allow-partial-fractures >/dev/null 2>"$work/err$n" || rc=$?
  read -r wall kb <"$work/time"
  python3 - "$work/s$n.json" "$n" "$rc" "$wall" "$kb" <<'PY'
import json, sys
n, rc, wall, kb = sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5])
try:
    s = json.load(open(sys.argv[1]))
    tets = s["counts"]["tetrahedra"]
    print(n, rc, wall, kb // 1024, round(s["seconds"]["fractures"], 2), round(s["seconds"]["volumes"], 2), tets,
          round(1e6 * wall / max(tets, 1), 2))
except (OSError, KeyError, ValueError):
    print(n, rc, wall, kb // 1024, "-", "-", "-", "-")
PY
done
