#!/usr/bin/env python3
"""dfnconvert mesh --threads N writes the same bytes for N = 1, 2 and 4 (issue 11: the output is
byte-identical for every thread count), and the same stats but for their times and memory.

Inputs the mesher's unit tests do not use in these grids (and thesis Table 4.1's triangle in a
grid large enough for many chunks of each parallel loop): the Berre et al. 2021 benchmark
cases (tests/data/berre2021/csv) in hexahedral, tetrahedral and prismatic boxes, with the quality
pass (on by default) and without it, TetGen's quality refinement (--quality: every cut polyhedron
through TetGen; case 4 in a tetrahedral box with --quality stops TetGen on an assertion, with
any thread count, so case 3 carries it), and .msh 4.1 binary and ASCII, .msh 2.2 and .vtu output.

Usage: threads_identical.py DFNCONVERT TEST_DATA SCRATCH
"""
import filecmp
import json
import os
import shutil
import subprocess
import sys

# Thesis Table 4.1's triangle (a PorePy CSV with its domain row), written into the scratch folder.
TABLE41 = "table41.csv"
TABLE41_ROWS = "-1,-1,-1,1,1,1\n1.05,1.15,-1.2,-1.1,1.05,1.05,1.05,-1.2,1.15\n"

# name, fractures, box cells and type, tolerances (thesis values), extra options, output.
CASES = [
    ("case2_hex", "case2.csv", "6,6,6", "hex", "0.1", "0.1", ["--binary"], "msh"),
    ("case1_prism", "case1.csv", "5,5,5", "prism", "5", "0.1", [], "msh"),
    ("case3_tet", "case3.csv", "4,9,4", "tet", "0.0022", "0.012", [], "vtu"),
    ("case3_hex_no_optimize", "case3.csv", "5,11,5", "hex", "0.0022", "0.012", ["--no-optimize", "--format", "msh22"],
     "msh"),
    ("case3_prism_tetgen", "case3.csv", "4,9,4", "prism", "0.0022", "0.012", ["--quality", "--binary"], "msh"),
    ("case4_tet", "case4.csv", "10,10,10", "tet", "5", "0.2618", ["--binary"], "msh"),
    # Thesis Table 4.1's triangle in 40^3 hexahedra: two waves of the volume stage, many chunks
    # of every parallel loop and of the writer.
    ("table41_n40", TABLE41, "40,40,40", "hex", "0.0001", "0.01", ["--limit", "extended", "--binary"], "msh"),
]
THREADS = [1, 2, 4]
TIMING_KEYS = {"seconds", "peak_memory_bytes"}


def without_timing(value):
    """The stats without wall times and memory, which differ from run to run."""
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


def run(exe, data, scratch, case, threads):
    name, fractures, cells, cell_type, tol_dist, tol_angle, extra, ext = case
    out = os.path.join(scratch, "%s_t%d.%s" % (name, threads, ext))
    stats = os.path.join(scratch, "%s_t%d.json" % (name, threads))
    path = os.path.join(scratch, fractures) if fractures == TABLE41 else os.path.join(data, "berre2021", "csv", fractures)
    cmd = [exe, "mesh", "--fractures", path, "--cells", cells,
           "--cell-type", cell_type, "--tol-dist", tol_dist, "--tol-angle", tol_angle, "--allow-partial-fractures",
           "--threads", str(threads), "-q", "-o", out, "--stats", stats] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("%s: exit %d\n%s\n%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    with open(stats) as f:
        return out, json.load(f)


def main():
    exe, data, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    with open(os.path.join(scratch, TABLE41), "w") as f:
        f.write(TABLE41_ROWS)
    failures = []
    for case in CASES:
        reference_out, reference_stats = run(exe, data, scratch, case, THREADS[0])
        if case[0].endswith("tetgen") and reference_stats["polyhedra"]["meshed_by_tetgen"] == 0:
            failures.append("%s: no polyhedron went through TetGen; the case tests nothing of it" % case[0])
        for t in THREADS[1:]:
            out, stats = run(exe, data, scratch, case, t)
            if not filecmp.cmp(reference_out, out, shallow=False):
                failures.append("%s: %s differs from %s" % (case[0], out, reference_out))
            if without_timing(stats) != without_timing(reference_stats):
                failures.append("%s: the stats with %d threads differ from those with %d" % (case[0], t, THREADS[0]))
        print("%s: %d tetrahedra, %d by TetGen, identical for threads %s" %
              (case[0], reference_stats["counts"]["tetrahedra"], reference_stats["polyhedra"]["meshed_by_tetgen"],
               THREADS))
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
