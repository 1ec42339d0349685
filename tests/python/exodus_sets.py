"""Reads an Exodus II file that dfnconvert writes with independent readers: the netCDF4
module (the variables and dimensions the Exodus II format defines), meshio, and ncdump when
netcdf-bin is installed. Checks the named blocks, the side sets (each side, mapped to nodes
with the Exodus II numbering of TETRA sides, is a triangle of its group's block; each
triangle once), the node sets and the element variables coarse_id, physical and dim.

usage: exodus_sets.py DFNCONVERT DATA_DIR SCRATCH_DIR
Exit status 77 (skipped) when python3-netcdf4, python3-meshio or numpy is missing.
"""
import os
import shutil
import subprocess
import sys
from collections import Counter

try:
    import netCDF4
    import numpy as np
    import meshio
except ImportError as e:  # CI installs them (scripts/install-deps.sh)
    print("skipped: %s" % e)
    sys.exit(77)

# Exodus II side numbering of TETRA elements (1-based local nodes).
TETRA_SIDES = {1: (1, 2, 4), 2: (2, 3, 4), 3: (1, 4, 3), 4: (1, 3, 2)}

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def names(nc, var):
    if var not in nc.variables:
        return []
    v = nc.variables[var]
    v.set_auto_mask(False)
    return [b"".join(row).decode("utf-8").rstrip("\x00 ") for row in v[:]]


def main():
    dfnconvert, data, scratch = sys.argv[1:4]
    os.makedirs(scratch, exist_ok=True)
    out = os.path.join(scratch, "exodus_sets_case2.exo")
    fractures = os.path.join(data, "berre2021", "csv", "case2.csv")
    cmd = [dfnconvert, "mesh", "--box", "0,0,0,1,1,1", "--cells", "2,2,2", "--fractures", fractures,
           "--tol-dist", "0.1", "--tol-angle", "0.1", "-o", out]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        sys.exit("dfnconvert failed: " + " ".join(cmd))

    nc = netCDF4.Dataset(out)
    for var in ["eb_names", "ss_names", "ns_names", "name_elem_var", "vals_elem_var1eb1", "elem_ss1",
                "side_ss1", "node_ns1", "connect1", "ss_prop1", "ns_prop1"]:
        check(var in nc.variables, "variable %s" % var)
    for dim in ["num_el_blk", "num_side_sets", "num_node_sets", "num_side_ss1", "num_nod_ns1", "num_elem_var"]:
        check(dim in nc.dimensions, "dimension %s" % dim)
    eb = names(nc, "eb_names")
    ss = names(nc, "ss_names")
    ns = names(nc, "ns_names")
    var_names = names(nc, "name_elem_var")
    check(var_names[:3] == ["coarse_id", "physical", "dim"], "element variables %s" % var_names)
    check(len(set(eb)) == len(eb), "block names unique: %s" % eb)

    # Blocks: connectivity (1-based) and type; the element numbering is block after block.
    elements, blocks, first = [], {}, 0
    for b, name in enumerate(eb, start=1):
        conn = nc.variables["connect%d" % b]
        etype = conn.elem_type.upper()
        data_b = np.array(conn[:], dtype=np.int64)
        blocks[name] = (etype, data_b, first)
        elements.extend(tuple(row) for row in data_b)
        first += len(data_b)
        dim_expected = {"TETRA": 3, "TRI3": 2, "BAR2": 1}.get(etype)
        check(dim_expected is not None, "block %s type %s" % (name, etype))
        for v, vname in enumerate(var_names, start=1):
            key = "vals_elem_var%deb%d" % (v, b)
            check(key in nc.variables, key)
            vals = np.array(nc.variables[key][0])
            check(len(vals) == len(data_b), "%s length" % key)
            if vname == "dim":
                check(np.all(vals == dim_expected), "dim of block %s" % name)
            if vname == "coarse_id" and etype == "TETRA":
                check(np.all(vals >= 0), "coarse_id of block %s" % name)
            if vname == "physical":
                check(len(set(vals.tolist())) == 1 and vals[0] > 0, "physical of block %s" % name)

    # Side sets: every side is a triangle of the same-named TRI3 block, each triangle once.
    fractures_seen = [n for n in ss if n.startswith("fracture_") and not n.endswith("_boundary")]
    check(len(fractures_seen) == 9, "9 fracture side sets: %s" % ss)
    for k, name in enumerate(ss, start=1):
        elems = np.array(nc.variables["elem_ss%d" % k][:], dtype=np.int64)
        sides = np.array(nc.variables["side_ss%d" % k][:], dtype=np.int64)
        got = Counter()
        for e, s in zip(elems, sides):
            conn = elements[e - 1]
            check(len(conn) == 4, "side set %s: element %d is a tetrahedron" % (name, e))
            got[tuple(sorted(conn[i - 1] for i in TETRA_SIDES[int(s)]))] += 1
        check(name in blocks and blocks[name][0] == "TRI3", "side set %s has a TRI3 block" % name)
        want = Counter(tuple(sorted(row)) for row in blocks[name][1])
        check(got == want, "side set %s: its sides are its triangles, each once" % name)
    # Node sets: fractures and lines (intersections, fracture boundaries), their blocks' nodes.
    for name in fractures_seen:
        check(name in ns, "node set %s" % name)
    check(any(n.startswith("intersection_") for n in ns), "intersection node sets: %s" % ns)
    check(not any(n == "coarse_skeleton" for n in ns), "no node set for the skeleton")
    for k, name in enumerate(ns, start=1):
        nodes = np.array(nc.variables["node_ns%d" % k][:], dtype=np.int64)
        want = sorted(set(np.unique(blocks[name][1]).tolist()))
        check(nodes.tolist() == want, "node set %s: the nodes of its block" % name)
    # One id per group: a side set and a node set share an id only when they share a name.
    ss_ids = dict(zip(ss, np.array(nc.variables["ss_prop1"][:]).tolist()))
    ns_ids = dict(zip(ns, np.array(nc.variables["ns_prop1"][:]).tolist()))
    for name, i in ns_ids.items():
        for other, j in ss_ids.items():
            check((i == j) == (name == other), "ids: node set %s %d, side set %s %d" % (name, i, other, j))
    nc.close()

    # meshio: cells, point sets and cell data.
    m = meshio.read(out, file_format="exodus")
    check(sum(len(c.data) for c in m.cells) == len(elements), "meshio cell count")
    for name in ns:
        check(name in m.point_sets, "meshio point set %s" % name)
    for name in ["coarse_id", "physical", "dim"]:
        check(name in m.cell_data, "meshio cell data %s" % name)

    # ncdump (netcdf-bin), a weak check that the C netCDF tools read the header.
    ncdump = shutil.which("ncdump")
    if ncdump:
        head = subprocess.run([ncdump, "-h", out], capture_output=True, text=True)
        check(head.returncode == 0, "ncdump -h exit status")
        for word in ["eb_names", "ss_names", "ns_names", "elem_ss1", "node_ns1"]:
            check(word in head.stdout, "ncdump lists %s" % word)
    else:
        print("note: ncdump not found (netcdf-bin); skipped that check")

    print("%d blocks, %d side sets, %d node sets, %d elements" % (len(eb), len(ss), len(ns), len(elements)))
    if failures:
        sys.exit("%d checks failed" % len(failures))
    print("all checks passed")


main()
