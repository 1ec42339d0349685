#!/usr/bin/python3
"""The key property of meshing a coarse mesh by parts (docs/scaling.md): mesh the two halves
of a box as separate processes, at the same time, and compare the fine triangles that each
half puts on the shared coarse plane x = X. Equal sets mean the two refinements of every
shared coarse face agree bitwise. Also times the whole box against the slower half.

    /usr/bin/python3 bench/two_halves.py [--exe build/release/apps/dfnconvert/dfnconvert]
        [--work /tmp/dfnkit-halves]

Runs Berre case 3 (tests/data/berre2021/csv/case3.csv, box 0..1 x 0..2.25 x 0..1, split at
x = 0.5, each half 3x9x4 cells) in hex, tet and prism boxes, at TolDist/TolAngle 0/0, the
thesis' 0.0022/0.012 and a large 0.02/0.2, with and without the quality pass. Needs Debian's
python3-meshio and numpy. Prints one line per run; exit 0 whatever it finds.
"""
import argparse
import os
import subprocess
import sys
import time

import meshio
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def faces_on_plane(path, x0):
    """The tetrahedra's faces with all three corners on x = x0, as sorted coordinate triples."""
    m = meshio.read(path)
    p = m.points
    out = set()
    for block in m.cells:
        if block.type != "tetra":
            continue
        t = block.data
        for f in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)):
            q = t[:, f]
            on = np.all(p[q, 0] == x0, axis=1)
            for row in q[on]:
                out.add(tuple(sorted(tuple(p[i]) for i in row)))
    return out


def mesh_args(exe, box, cells, cell_type, csv, tol_dist, tol_angle, optimize, out):
    args = [exe, "mesh", "--box", ",".join(map(str, box)), "--cells", ",".join(map(str, cells)),
            "--cell-type", cell_type, "--fractures", csv, "--tol-dist", str(tol_dist), "--tol-angle",
            str(tol_angle), "-o", out, "-q", "--allow-partial-fractures"]
    return args if optimize else args + ["--no-optimize"]


def run(exe, work, cell_type, tol, optimize):
    csv = os.path.join(REPO, "tests", "data", "berre2021", "csv", "case3.csv")
    tag = f"{cell_type}_{tol[0]}_{tol[1]}_{'opt' if optimize else 'noopt'}"
    a, b, whole = (os.path.join(work, f"{tag}_{s}.msh") for s in ("a", "b", "whole"))
    t0 = time.perf_counter()
    pa = subprocess.Popen(mesh_args(exe, (0, 0, 0, 0.5, 2.25, 1), (3, 9, 4), cell_type, csv, *tol, optimize, a),
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pb = subprocess.Popen(mesh_args(exe, (0.5, 0, 0, 1, 2.25, 1), (3, 9, 4), cell_type, csv, *tol, optimize, b),
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    codes = (pa.wait(), pb.wait())
    halves = time.perf_counter() - t0
    t0 = time.perf_counter()
    cw = subprocess.run(mesh_args(exe, (0, 0, 0, 1, 2.25, 1), (6, 9, 4), cell_type, csv, *tol, optimize, whole),
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    single = time.perf_counter() - t0
    if codes != (0, 0):
        return f"{tag}: a half failed (exit {codes})"
    fa, fb = faces_on_plane(a, 0.5), faces_on_plane(b, 0.5)
    verdict = "identical" if fa == fb else f"DIFFER ({len(fa - fb)} only in the lower half, {len(fb - fa)} only in the upper)"
    return (f"{tag}: {len(fa)} / {len(fb)} triangles on x = 0.5, {verdict}; halves in parallel {halves:.2f} s, "
            f"whole box {single:.2f} s (exit {cw})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default=os.path.join(REPO, "build", "release", "apps", "dfnconvert", "dfnconvert"))
    ap.add_argument("--work", default="/tmp/dfnkit-halves")
    o = ap.parse_args()
    os.makedirs(o.work, exist_ok=True)
    for optimize in (False, True):
        for tol in ((0, 0), (0.0022, 0.012), (0.02, 0.2)):
            for cell_type in ("hex", "tet", "prism"):
                print(run(o.exe, o.work, cell_type, tol, optimize), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
