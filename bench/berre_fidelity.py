#!/usr/bin/python3
"""Fidelity of dfnconvert mesh on the Berre et al. (2021) cases, measured independently.

One command (from the repository root, after `cmake --preset release && cmake --build
--preset release`):

    nice bench/berre_fidelity.py [--grids quick|full] [--cases 1,2,3,4]
        [--exe build/release/apps/dfnconvert/dfnconvert] [--make-box build/release/bench/make_box_msh]
        [--jobs 1] [--timeout 600] [--memory-mb 4096] [--work /tmp/dfnkit-fidelity]
        [--json FILE] [--md FILE] [--no-thesis] [--no-gmsh-check]

Needs Debian's python3 (numpy, python3-meshio, python3-gmsh), GNU time (/usr/bin/time) and
prlimit (util-linux).

For each case (tests/data/berre2021/csv/case{1..4}.csv; the box is the CSV's first row) at the
thesis' tolerances (TolDist/TolAngle: case 1 5/0.1, case 2 0.1/0.1, case 3 0.0022/0.012,
case 4 5/0.2618), with the CSV default limit (recovered), in several box grids of hexahedra
and in tetrahedral and prismatic boxes, it:

1. runs `dfnconvert mesh --box ... --cells ... --cell-type ... --fractures CSV --tol-dist
   --tol-angle -o X.msh --stats X.json` under a time-out and an address-space limit
   (RLIMIT_AS, via prlimit), recording exit code, error message, wall seconds and peak RSS
   (GNU time);
2. runs `dfnconvert check X.msh --fractures CSV --coarse BOX.msh --tol-dist --tol-angle`
   (BOX.msh written by bench/make_box_msh --box, the coarse mesh the run refined);
3. reads X.msh with meshio and measures, without dfnkit: tetrahedra, signed volumes (<= 0
   counted), gamma as the thesis defines it (eq. 2.3.6: 6 sqrt(6) V / (sum of face areas x
   longest edge)), per fracture the area of its `fracture_<i>` triangles against its polygon
   clipped to the box (area ratio; `dropped` when it has no triangle, `partial` when short by
   more than perimeter x TolDist + 1 %), boundary edges of the surface that lie inside the
   polygon farther than 2 TolDist from its clipped boundary (hole rims), and the
   `intersection_<i>_<j>` groups against the pairs of clipped polygons closer than TolDist
   (computed here from the polygons' edges and faces; mismatches are listed both ways).

The gamma computed here is checked once against Gmsh's own on one mesh (Gmsh 4.8 exports it
as mesh statistics, Print.PostGamma; its Python API has no getElementQualities yet), and
against 3 x inradius / circumradius, to show which formula Gmsh uses.

Also the thesis' own inputs (tests/data/dfnmesh/examples/flemisch_benchmark/fl_case*.json with
their coarse meshes): gamma min/mean against the thesis' tables (case 1 0.131/0.683, case 3
0.032/0.656, case 4 0.035/0.841).

Output: one markdown table (to --md or stdout) and a JSON file with every figure (--json,
default WORK/berre_fidelity.json). Exit code 0 whatever the mesher did (the goals are for
the reader); 2 on a usage error. Figures and the run they came from: docs/benchmarks.md,
"Fidelity".
"""
import argparse
import json
import math
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(REPO, "tests", "data")

# TolDist (length units) and TolAngle (radians) of the thesis' runs.
CASES = {
    1: {"csv": "case1.csv", "tol_dist": 5.0, "tol_angle": 0.1},
    2: {"csv": "case2.csv", "tol_dist": 0.1, "tol_angle": 0.1},
    3: {"csv": "case3.csv", "tol_dist": 0.0022, "tol_angle": 0.012},
    4: {"csv": "case4.csv", "tol_dist": 5.0, "tol_angle": 0.2618},
}
# (cell type, cells). quick: three hexahedral grids, one tetrahedral and one prismatic box
# per case; full adds more (odd counts among them, and the grids issue 10 names).
GRIDS = {
    "quick": {
        1: [("hex", (4, 4, 4)), ("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("tet", (4, 4, 4)), ("prism", (5, 5, 5))],
        2: [("hex", (4, 4, 4)), ("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("tet", (4, 4, 4)), ("prism", (5, 5, 5))],
        3: [("hex", (4, 9, 4)), ("hex", (5, 11, 5)), ("hex", (8, 18, 8)), ("tet", (4, 9, 4)), ("prism", (4, 9, 4))],
        4: [("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("hex", (10, 10, 10)), ("tet", (5, 5, 5)),
            ("prism", (5, 5, 5))],
    },
    "full": {
        1: [("hex", (4, 4, 4)), ("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("hex", (10, 10, 10)), ("tet", (4, 4, 4)),
            ("tet", (5, 5, 5)), ("prism", (5, 5, 5)), ("prism", (7, 11, 5))],
        2: [("hex", (4, 4, 4)), ("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("hex", (10, 10, 10)), ("tet", (4, 4, 4)),
            ("tet", (5, 5, 5)), ("prism", (5, 5, 5)), ("prism", (7, 11, 5))],
        3: [("hex", (4, 9, 4)), ("hex", (5, 11, 5)), ("hex", (7, 11, 5)), ("hex", (8, 18, 8)), ("tet", (4, 9, 4)),
            ("tet", (5, 11, 5)), ("prism", (4, 9, 4)), ("prism", (7, 11, 5))],
        4: [("hex", (5, 5, 5)), ("hex", (7, 11, 5)), ("hex", (10, 10, 10)), ("hex", (20, 20, 20)),
            ("tet", (5, 5, 5)), ("tet", (10, 10, 10)), ("prism", (5, 5, 5)), ("prism", (10, 10, 10))],
    },
}
THESIS = {1: (0.131, 0.683), 3: (0.032, 0.656), 4: (0.035, 0.841)}  # gamma min / mean of its tables
THESIS_INPUTS = {1: "fl_case1.json", 2: "fl_case2.json", 3: "fl_case3.json", 4: "fl_case4.json"}


# ----------------------------------------------------------------------------- processes

def run_limited(cmd, timeout, memory_bytes, log_path):
    """Runs cmd under `prlimit --as` (RLIMIT_AS) and GNU time (peak RSS of cmd itself: a child
    forked from this Python process would report Python's size, which the high-water mark
    keeps across exec), with a wall-clock time-out; output to log_path. Returns exit code
    (negative: killed by that signal), seconds, peak RSS in MB, timed-out flag."""
    rss_path = log_path + ".rss"
    wrapped = ["/usr/bin/time", "-f", "%M", "-o", rss_path, "prlimit", f"--as={memory_bytes}", "--"] + cmd
    with open(log_path, "w") as log:
        t0 = time.monotonic()
        p = subprocess.Popen(wrapped, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        timed_out = []
        timer = threading.Timer(timeout, lambda: (timed_out.append(1), os.killpg(p.pid, 9)))
        timer.start()
        code = p.wait()
        timer.cancel()
        seconds = time.monotonic() - t0
    rss, lines = 0.0, []
    try:
        lines = [l.strip() for l in open(rss_path) if l.strip()]
        rss = int(lines[-1]) / 1024.0
    except (OSError, ValueError, IndexError):
        pass
    for l in lines:  # GNU time: "Command terminated by signal N"
        if l.startswith("Command terminated by signal"):
            code = -int(l.split()[-1])
    return code, seconds, rss, bool(timed_out)


def error_message(log_path):
    """The last line of dfnconvert's output that is not a warning (its error or summary)."""
    try:
        lines = [l.strip() for l in open(log_path, errors="replace") if l.strip()]
    except OSError:
        return ""
    errors = [l for l in lines if "warning:" not in l]
    return (errors[-1] if errors else lines[-1] if lines else "")[:300]


# ----------------------------------------------------------------------------- geometry

def read_csv(path):
    rows = [l.strip() for l in open(path) if l.strip() and not l.lstrip().startswith("#")]
    box = [float(v) for v in rows[0].split(",")]
    polys = []
    for r in rows[1:]:
        v = [float(x) for x in r.split(",")]
        polys.append(np.array(v).reshape(-1, 3))
    return np.array(box[:3]), np.array(box[3:]), polys


def clip_to_box(poly, lo, hi):
    """Sutherland-Hodgman against the six planes of the box (the polygon is convex)."""
    pts = [np.asarray(p, float) for p in poly]
    for a in range(3):
        for upper in (False, True):
            level = hi[a] if upper else lo[a]
            inside = (lambda p: p[a] <= level) if upper else (lambda p: p[a] >= level)
            out = []
            for i in range(len(pts)):
                p, q = pts[i], pts[(i + 1) % len(pts)]
                if inside(p):
                    out.append(p)
                if inside(p) != inside(q):
                    t = (level - p[a]) / (q[a] - p[a])
                    x = p + t * (q - p)
                    x[a] = level
                    out.append(x)
            pts = out
            if not pts:
                return np.zeros((0, 3))
    return np.array(pts)


def newell(poly):
    s = np.zeros(3)
    for i in range(len(poly)):
        s += np.cross(poly[i], poly[(i + 1) % len(poly)])
    return s


def polygon_area(poly):
    return 0.5 * np.linalg.norm(newell(poly)) if len(poly) >= 3 else 0.0


def polygon_perimeter(poly):
    return float(sum(np.linalg.norm(poly[(i + 1) % len(poly)] - poly[i]) for i in range(len(poly))))


def point_segment_distance(x, a, b):
    """Distances of points x (n x 3) to the segment ab."""
    d = b - a
    dd = float(d @ d)
    t = np.clip(((x - a) @ d) / dd, 0, 1) if dd > 0 else np.zeros(len(x))
    return np.linalg.norm(x - (a + np.outer(t, d)), axis=1)


def inside_convex(x, poly, n):
    """Whether the projections of points x (n x 3) on the polygon's plane are inside it."""
    ok = np.ones(len(x), bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        ok &= (np.cross(b - a, x - a) @ n) >= 0
    return ok


def segment_segment_distance(p1, q1, p2, q2):
    """Closest distance of two segments (Ericson, Real-Time Collision Detection 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    if a <= 0 and e <= 0:
        return float(np.linalg.norm(r))
    if a <= 0:
        s, t = 0.0, np.clip(f / e, 0, 1)
    else:
        c = d1 @ r
        if e <= 0:
            s, t = np.clip(-c / a, 0, 1), 0.0
        else:
            b = d1 @ d2
            den = a * e - b * b
            s = np.clip((b * f - c * e) / den, 0, 1) if den > 0 else 0.0
            t = (b * s + f) / e
            if t < 0:
                s, t = np.clip(-c / a, 0, 1), 0.0
            elif t > 1:
                s, t = np.clip((b - c) / a, 0, 1), 1.0
    return float(np.linalg.norm(p1 + d1 * s - (p2 + d2 * t)))


def point_polygon_distance(x, poly, n):
    h = (x - poly[0]) @ n
    if inside_convex(x[None, :], poly, n)[0]:
        return abs(float(h))
    return float(min(point_segment_distance(x[None, :], poly[i], poly[(i + 1) % len(poly)])[0]
                     for i in range(len(poly))))


def segment_polygon_distance(a, b, poly, n):
    ha, hb = (a - poly[0]) @ n, (b - poly[0]) @ n
    if ha * hb < 0:  # crosses the plane: at a point inside the polygon, the distance is 0
        x = a + (ha / (ha - hb)) * (b - a)
        if inside_convex(x[None, :], poly, n)[0]:
            return 0.0
    d = min(point_polygon_distance(a, poly, n), point_polygon_distance(b, poly, n))
    for i in range(len(poly)):
        d = min(d, segment_segment_distance(a, b, poly[i], poly[(i + 1) % len(poly)]))
    return d


def polygon_distance(A, B):
    """Distance of two convex planar polygons: it is reached on an edge of one of them."""
    na, nb = newell(A), newell(B)
    na, nb = na / np.linalg.norm(na), nb / np.linalg.norm(nb)
    d = math.inf
    for i in range(len(A)):
        d = min(d, segment_polygon_distance(A[i], A[(i + 1) % len(A)], B, nb))
    for i in range(len(B)):
        d = min(d, segment_polygon_distance(B[i], B[(i + 1) % len(B)], A, na))
    return d


def contacts(clipped, tol):
    """Pairs (i, j) of clipped polygons closer than tol, with their distances."""
    out = {}
    boxes = [(P.min(axis=0), P.max(axis=0)) if len(P) >= 3 else None for P in clipped]
    for i in range(len(clipped)):
        for j in range(i + 1, len(clipped)):
            if boxes[i] is None or boxes[j] is None:
                continue
            if np.any(boxes[i][0] > boxes[j][1] + tol) or np.any(boxes[j][0] > boxes[i][1] + tol):
                continue
            d = polygon_distance(clipped[i], clipped[j])
            if d <= tol:
                out[(i, j)] = d
    return out


# ----------------------------------------------------------------------------- mesh reading

def gamma_thesis(P):
    """Thesis eq. 2.3.6 (Gmsh's older gamma): 6 sqrt(6) V / (sum of face areas x longest edge).
    P: tets x 4 x 3. Returns (gamma, signed volume)."""
    a, b, c, d = P[:, 0], P[:, 1], P[:, 2], P[:, 3]
    vol = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6
    area = lambda x, y, z: 0.5 * np.linalg.norm(np.cross(y - x, z - x), axis=1)
    S = area(a, b, c) + area(a, b, d) + area(a, c, d) + area(b, c, d)
    E = np.max([np.linalg.norm(u - v, axis=1) for u, v in ((a, b), (a, c), (a, d), (b, c), (b, d), (c, d))], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(S * E > 0, 6 * math.sqrt(6) * np.abs(vol) / (S * E), 0.0)
    return np.clip(g, 0, 1), vol


def gamma_radius_ratio(P):
    """3 x inradius / circumradius (what Gmsh 4's getElementQualities calls gamma, we expect)."""
    a, b, c, d = P[:, 0], P[:, 1], P[:, 2], P[:, 3]
    u, v, w = b - a, c - a, d - a
    vol6 = np.einsum("ij,ij->i", u, np.cross(v, w))
    area = lambda x, y, z: 0.5 * np.linalg.norm(np.cross(y - x, z - x), axis=1)
    S = area(a, b, c) + area(a, b, d) + area(a, c, d) + area(b, c, d)
    num = (np.einsum("ij,ij->i", u, u)[:, None] * np.cross(v, w) + np.einsum("ij,ij->i", v, v)[:, None] * np.cross(w, u)
           + np.einsum("ij,ij->i", w, w)[:, None] * np.cross(u, v))
    with np.errstate(invalid="ignore", divide="ignore"):
        R = np.linalg.norm(num, axis=1) / np.abs(2 * vol6)
        rin = np.abs(vol6) / 2 / S  # 3 V / S with V = vol6 / 6
        return np.where(np.isfinite(R), 3 * rin / R, 0.0)


def read_groups(path):
    """meshio reading: points, tets (n x 4), and {group name: (dim, cells)} from the physical
    groups (gmsh:physical cell data and field_data)."""
    import meshio
    m = meshio.read(path)
    dims = {"vertex": 0, "line": 1, "triangle": 2, "quad": 2, "tetra": 3}
    tag_name = {(int(v[1]), int(v[0])): k for k, v in m.field_data.items()}
    groups = {}
    tets = []
    phys = m.cell_data.get("gmsh:physical")
    for bi, block in enumerate(m.cells):
        if block.type == "tetra":
            tets.append(block.data)
        dim = dims.get(block.type)
        if phys is None or dim is None:
            continue
        tags = np.asarray(phys[bi])
        for t in np.unique(tags):
            name = tag_name.get((dim, int(t)))
            if name is None:
                continue
            cells = block.data[tags == t]
            if name in groups:
                groups[name] = (dim, np.vstack([groups[name][1], cells]))
            else:
                groups[name] = (dim, cells)
    tets = np.vstack(tets) if tets else np.zeros((0, 4), int)
    return m.points, tets, groups


def rim_edges_inside(points, tris, clipped, normal, limit):
    """Boundary edges of the surface triangles whose midpoints are inside the clipped polygon
    and farther than `limit` from its boundary: the rims of holes."""
    e = np.sort(np.vstack([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    boundary = uniq[counts == 1]
    if len(boundary) == 0 or len(clipped) < 3:
        return 0, 0.0
    mid = 0.5 * (points[boundary[:, 0]] + points[boundary[:, 1]])
    dist = np.full(len(mid), np.inf)
    for i in range(len(clipped)):
        dist = np.minimum(dist, point_segment_distance(mid, clipped[i], clipped[(i + 1) % len(clipped)]))
    inside = inside_convex(mid, clipped, normal)
    far = inside & (dist > limit)
    return int(far.sum()), float(dist[inside].max()) if inside.any() else 0.0


def measure_mesh(msh, polys, lo, hi, tol_dist, recovered=True):
    """Everything measured with meshio and numpy (no dfnkit)."""
    points, tets, groups = read_groups(msh)
    out = {"tets": int(len(tets))}
    if len(tets):
        g, vol = gamma_thesis(points[tets])
        out.update(gamma_min=float(g.min()), gamma_mean=float(g.mean()),
                   pct_below_0p1=float(100 * (g < 0.1).mean()), below_0p01=int((g < 0.01).sum()),
                   nonpositive=int((vol <= 0).sum()), flat=int((g < 1e-6).sum()))
    clipped = [clip_to_box(P, lo, hi) for P in polys]
    fr = []
    for i, (P, C) in enumerate(zip(polys, clipped)):
        expect = polygon_area(C)
        dim, tris = groups.get(f"fracture_{i}", (2, np.zeros((0, 3), int)))
        tris = tris[:, :3] if len(tris) else tris
        area = float(0.5 * np.linalg.norm(np.cross(points[tris[:, 1]] - points[tris[:, 0]],
                                                   points[tris[:, 2]] - points[tris[:, 0]]), axis=1).sum()) if len(tris) else 0.0
        n = newell(C) if len(C) >= 3 else newell(P)
        n = n / np.linalg.norm(n)
        rim, rim_max = rim_edges_inside(points, tris, C, n, 2 * tol_dist + 1e-9 * np.linalg.norm(hi - lo)) \
            if len(tris) and expect > 0 else (0, 0.0)
        ratio = area / expect if expect > 0 else None
        slack = (polygon_perimeter(C) * tol_dist / expect + 0.01) if expect > 0 else 0
        state = "outside" if expect <= 0 else "dropped" if len(tris) == 0 else \
            ("partial" if recovered and ratio < 1 - slack else "whole")
        fr.append({"index": i, "triangles": int(len(tris)), "area": area, "clipped_area": expect, "ratio": ratio,
                   "state": state, "rim_edges_inside": rim, "rim_max_distance": rim_max})
    out["fractures"] = fr
    ratios = [f["ratio"] for f in fr if f["ratio"] is not None]
    out["min_area_ratio"] = min(ratios) if ratios else None
    out["dropped"] = sum(f["state"] == "dropped" for f in fr)
    out["partial"] = sum(f["state"] == "partial" for f in fr)
    out["rim_edges_inside"] = sum(f["rim_edges_inside"] for f in fr)
    cont = contacts(clipped, tol_dist)
    present = {}
    for name, (dim, cells) in groups.items():
        if name.startswith("intersection_") and dim == 1:
            i, j = (int(x) for x in name.split("_")[1:3])
            present[(min(i, j), max(i, j))] = len(cells)
    out["contacts"] = len(cont)
    out["missing_intersections"] = [[i, j, cont[(i, j)]] for (i, j) in sorted(cont) if present.get((i, j), 0) == 0]
    out["extra_intersections"] = [[i, j] for (i, j) in sorted(present) if (i, j) not in cont]
    return out


def verify_gamma_with_gmsh(msh, work):
    """Our gamma against Gmsh's own on one mesh. Gmsh 4.8's Python API has no
    getElementQualities (later releases do), so the mesh statistics are exported as a
    post-processing view (Print.PostGamma: MElement::gammaShapeMeasure per element, 6 digits)
    and the sorted values are compared with ours, and with 3 x inradius / circumradius."""
    try:
        import gmsh
    except ImportError as e:
        return {"error": str(e)}
    pos = os.path.join(work, "gamma_check.pos")
    gmsh.initialize(["", "-v", "0"])
    try:
        gmsh.open(msh)
        for o in ("PostElementary", "PostElement", "PostSICN", "PostSIGE", "PostDisto", "PostEta"):
            gmsh.option.setNumber("Print." + o, 0)
        gmsh.option.setNumber("Print.PostGamma", 1)
        gmsh.write(pos)
        version = gmsh.__version__
    finally:
        gmsh.finalize()
    theirs = []
    for line in open(pos):
        if line.startswith("SS("):
            theirs.append(float(line[line.index("{") + 1:].split(",")[0]))
    theirs = np.sort(np.array(theirs))
    points, tets, _ = read_groups(msh)
    g, _ = gamma_thesis(points[tets])
    rr = gamma_radius_ratio(points[tets])
    if len(theirs) != len(g):
        return {"mesh": msh, "error": f"{len(theirs)} gmsh values for {len(g)} tetrahedra"}
    return {"mesh": os.path.basename(msh), "tets": int(len(g)), "gmsh_version": version,
            "max_abs_diff_thesis_gamma": float(np.abs(theirs - np.sort(g)).max()),
            "max_abs_diff_3_rin_over_R": float(np.abs(theirs - np.sort(rr)).max()),
            "gmsh_gamma_min": float(theirs.min()), "our_gamma_min": float(g.min())}


# ----------------------------------------------------------------------------- runs

def coarse_box(args, lo, hi, cells, ctype, path):
    if not os.path.exists(args.make_box):
        return None
    box = ",".join(repr(float(v)) for v in list(lo) + list(hi))
    r = subprocess.run([args.make_box, *map(str, cells), path, "--type", ctype, "--box", box],
                       capture_output=True, text=True)
    return path if r.returncode == 0 else None


def parse_check(log_path):
    text = open(log_path, errors="replace").read()
    two = "two-scale check: ok" in text
    problems = [l.strip() for l in text.splitlines() if "problem" in l.lower() or "FAILED" in l]
    return two, problems[:6]


def stats_holes(stats_path):
    try:
        st = json.load(open(stats_path))
    except (OSError, ValueError):
        return None
    fr = st.get("fractures", [])
    # The stats JSON has no skipped_sub_polygons: a cut left out is one warning.
    left_out = [w for w in st.get("warnings", []) if "sub-polygon in coarse element" in w and "is left out" in w]
    return {"left_out_cuts": len(left_out),
            "empty_fractures": sum(f.get("surface_triangles", 1) == 0 for f in fr),
            "gamma_min_dfnkit": st.get("quality", {}).get("min")}


def one_run(args, case, ctype, cells):
    c = CASES[case]
    csv = os.path.join(DATA, "berre2021", "csv", c["csv"])
    lo, hi, polys = read_csv(csv)
    name = f"case{case}_{ctype}_{'x'.join(map(str, cells))}"
    base = os.path.join(args.work, name)
    msh, stats, log = base + ".msh", base + ".json", base + ".log"
    for p in (msh, stats):
        if os.path.exists(p):
            os.remove(p)
    box = ",".join(repr(float(v)) for v in list(lo) + list(hi))
    cmd = [args.exe, "mesh", "--box", box, "--cells", ",".join(map(str, cells)), "--cell-type", ctype,
           "--fractures", csv, "--tol-dist", repr(c["tol_dist"]), "--tol-angle", repr(c["tol_angle"]),
           "-o", msh, "--stats", stats]
    code, secs, rss, timed_out = run_limited(cmd, args.timeout, args.memory_mb << 20, log)
    run = {"case": case, "cell_type": ctype, "cells": list(cells), "tol_dist": c["tol_dist"],
           "tol_angle": c["tol_angle"], "command": " ".join(cmd), "exit": code, "timed_out": timed_out,
           "message": error_message(log), "seconds": round(secs, 2), "peak_rss_mb": round(rss, 1)}
    h = stats_holes(stats)
    if h:
        run.update(h)
    if code != 0 or not os.path.exists(msh):
        return run
    coarse = coarse_box(args, lo, hi, cells, ctype, base + "_coarse.msh")
    ccmd = [args.exe, "check", msh, "--fractures", csv, "--tol-dist", repr(c["tol_dist"]),
            "--tol-angle", repr(c["tol_angle"])] + (["--coarse", coarse] if coarse else [])
    ccode, _, _, _ = run_limited(ccmd, args.timeout, args.memory_mb << 20, base + "_check.log")
    run["check_exit"] = ccode
    run["check_two_scale_ok"], run["check_problems"] = parse_check(base + "_check.log")
    run["check_coarse"] = bool(coarse)
    run["independent"] = ind = measure_mesh(msh, polys, lo, hi, c["tol_dist"])
    if run.get("gamma_min_dfnkit") is not None and "gamma_min" in ind:
        run["gamma_min_agrees_with_dfnkit"] = abs(run["gamma_min_dfnkit"] - ind["gamma_min"]) <= 1e-9
    return run


def thesis_run(args, case):
    folder = os.path.join(DATA, "dfnmesh", "examples", "flemisch_benchmark")
    cfg = os.path.join(folder, THESIS_INPUTS[case])
    base = os.path.join(args.work, f"thesis_fl_case{case}")
    msh, stats, log = base + ".msh", base + ".json", base + ".log"
    renumber = ["--renumber-duplicates"] if case == 4 else []
    # Truncated fractures that cover no coarse cell have no surface, in the original tool too:
    # the mesh is written anyway, and the stats count them.
    cmd = [args.exe, "mesh", cfg, "-o", msh, "--stats", stats, "--allow-empty-fractures"] + renumber
    code, secs, rss, timed_out = run_limited(cmd, args.timeout, args.memory_mb << 20, log)
    run = {"case": case, "input": os.path.relpath(cfg, REPO), "command": " ".join(cmd), "exit": code,
           "timed_out": timed_out, "message": error_message(log), "seconds": round(secs, 2),
           "peak_rss_mb": round(rss, 1), "thesis_gamma": THESIS.get(case)}
    h = stats_holes(stats)
    if h:
        run.update(h)
    if code != 0 or not os.path.exists(msh):
        return run
    ccode, _, _, _ = run_limited([args.exe, "check", msh, "--fractures", cfg] + renumber, args.timeout,
                                 args.memory_mb << 20, base + "_check.log")
    run["check_exit"] = ccode
    run["check_two_scale_ok"], run["check_problems"] = parse_check(base + "_check.log")
    points, tets, _ = read_groups(msh)
    if len(tets):
        g, vol = gamma_thesis(points[tets])
        run["independent"] = {"tets": int(len(tets)), "gamma_min": float(g.min()), "gamma_mean": float(g.mean()),
                              "pct_below_0p1": float(100 * (g < 0.1).mean()), "nonpositive": int((vol <= 0).sum()),
                              "flat": int((g < 1e-6).sum())}
    return run


# ----------------------------------------------------------------------------- report

def fmt(x, spec=".3g"):
    return "—" if x is None else format(x, spec)


def table(runs):
    head = ("| case | cells | exit | message | check | tets | γ min | % γ<0.1 | V≤0 / γ<1e-6 | min area ratio "
            "| dropped / partial | rim edges | intersections missing / contacts | cuts left out | s | MB |")
    rows = [head, "|" + "---|" * 16]
    for r in runs:
        ind = r.get("independent", {})
        chk = "—" if "check_exit" not in r else ("ok" if r["check_exit"] == 0 else "FAILED")
        msg = "" if r["exit"] == 0 else (("time-out; " if r["timed_out"] else "") +
                                         r["message"].replace("dfnconvert: ", "")[:110])
        miss = ind.get("missing_intersections")
        rows.append("| {} | {} {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            r["case"], r["cell_type"], "x".join(map(str, r["cells"])), r["exit"], msg.replace("|", "/"), chk,
            ind.get("tets", "—"), fmt(ind.get("gamma_min")), fmt(ind.get("pct_below_0p1"), ".1f"),
            f"{ind['nonpositive']} / {ind['flat']}" if "flat" in ind else "—", fmt(ind.get("min_area_ratio"), ".4f"),
            f"{ind['dropped']} / {ind['partial']}" if "dropped" in ind else "—", ind.get("rim_edges_inside", "—"),
            f"{len(miss)} / {ind['contacts']}" if miss is not None else "—", r.get("left_out_cuts", "—"),
            r["seconds"], r["peak_rss_mb"]))
    return "\n".join(rows)


def thesis_table(runs):
    rows = ["| input | exit | message | check | tets | γ min / mean (independent) | thesis γ min / mean | % γ<0.1 "
            "| V≤0 / γ<1e-6 | cuts left out / empty fractures | s |", "|" + "---|" * 11]
    for r in runs:
        ind = r.get("independent", {})
        th = r.get("thesis_gamma")
        chk = "—" if "check_exit" not in r else ("ok" if r["check_exit"] == 0 else "FAILED")
        rows.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
            os.path.basename(r["input"]), r["exit"], "" if r["exit"] == 0 else r["message"][:90].replace("|", "/"),
            chk, ind.get("tets", "—"),
            f"{fmt(ind.get('gamma_min'))} / {fmt(ind.get('gamma_mean'))}" if ind else "—",
            f"{th[0]} / {th[1]}" if th else "—", fmt(ind.get("pct_below_0p1"), ".1f"),
            f"{ind['nonpositive']} / {ind['flat']}" if "flat" in ind else "—",
            f"{r.get('left_out_cuts', '—')} / {r.get('empty_fractures', '—')}", r["seconds"]))
    return "\n".join(rows)


def goals(runs):
    n = len(runs)
    exit0 = sum(r["exit"] == 0 for r in runs)
    check = sum(r.get("check_exit") == 0 for r in runs)
    ind = [r["independent"] for r in runs if "independent" in r]
    whole = sum(r["independent"]["dropped"] == 0 and r["independent"]["partial"] == 0 and
                r["independent"]["rim_edges_inside"] == 0 and r.get("left_out_cuts", 0) == 0
                for r in runs if "independent" in r)
    inter = sum(not i["missing_intersections"] for i in ind)
    gmin = sum(i.get("gamma_min", 0) >= 0.01 for i in ind)
    share = sum(i.get("pct_below_0p1", 100) <= 1 for i in ind)
    return (f"Goals over {n} runs: exit 0 in {exit0}; check passes in {check}; every fracture whole (no cut left out, "
            f"no fracture dropped or partial, no hole rim) in {whole}; every contact an intersection group in {inter}; γ min ≥ 0.01 in "
            f"{gmin}; at most 1 % of tetrahedra with γ < 0.1 in {share}.")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=os.path.join(REPO, "build", "release", "apps", "dfnconvert", "dfnconvert"))
    ap.add_argument("--make-box", default=os.path.join(REPO, "build", "release", "bench", "make_box_msh"))
    ap.add_argument("--cases", default="1,2,3,4")
    ap.add_argument("--grids", choices=("quick", "full"), default="quick")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--memory-mb", type=int, default=4096)
    ap.add_argument("--work", default="/tmp/dfnkit-fidelity")
    ap.add_argument("--json")
    ap.add_argument("--md")
    ap.add_argument("--no-thesis", action="store_true")
    ap.add_argument("--no-gmsh-check", action="store_true")
    args = ap.parse_args()
    if not os.path.exists(args.exe):
        ap.error(f"no dfnconvert at {args.exe} (build the release preset, or give --exe)")
    os.makedirs(args.work, exist_ok=True)
    cases = [int(c) for c in args.cases.split(",")]
    todo = [(c, t, cells) for c in cases for (t, cells) in GRIDS[args.grids][c]]
    t0 = time.time()
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        runs = list(pool.map(lambda x: one_run(args, *x), todo))
        thesis = [] if args.no_thesis else list(pool.map(lambda c: thesis_run(args, c), cases))
    result = {"grids": args.grids, "exe": args.exe, "timeout": args.timeout, "memory_mb": args.memory_mb,
              "started": time.strftime("%Y-%m-%d %H:%M", time.localtime(t0)), "runs": runs, "thesis_inputs": thesis}
    if not args.no_gmsh_check:
        first = next((os.path.join(args.work, f"case{r['case']}_{r['cell_type']}_{'x'.join(map(str, r['cells']))}.msh")
                      for r in runs if r["exit"] == 0), None)
        if first:
            result["gmsh_gamma_check"] = verify_gamma_with_gmsh(first, args.work)
    md = [f"Berre et al. cases at the thesis' tolerances, recovered limit ({args.grids} grids, "
          f"{result['started']}, time-out {args.timeout:g} s, address space {args.memory_mb} MB):", "", table(runs),
          "", goals(runs)]
    if thesis:
        md += ["", "The thesis' own inputs:", "", thesis_table(thesis)]
    if "gmsh_gamma_check" in result:
        md += ["", "Gamma check against Gmsh: " + json.dumps(result["gmsh_gamma_check"])]
    text = "\n".join(md) + "\n"
    if args.md:
        open(args.md, "w").write(text)
    print(text)
    path = args.json or os.path.join(args.work, "berre_fidelity.json")
    json.dump(result, open(path, "w"), indent=1)
    print(f"JSON: {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
