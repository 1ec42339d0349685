"""dfnkit.mesh and dfnkit.check."""
import os
import warnings as _warnings

from . import _dfnkit
from ._fractures import Fractures, as_fractures
from ._mesh import Mesh, read


class MeshWarning(UserWarning):
    """What dfnconvert prints as "warning:" lines (readers, coarse mesh, mesher)."""


def _triple(value, name):
    if value is None:
        return None
    if isinstance(value, int):
        return (value, value, value)
    value = tuple(int(v) for v in value)
    if len(value) != 3:
        raise _dfnkit.InputError("%s: expected three counts (nx, ny, nz), got %d" % (name, len(value)))
    return value


def mesh(fractures=None, box=None, cells=None, cell_type="hex", coarse=None, pre_refine=0, limit=None,
         tol_dist=None, tol_angle=None, min_dihedral=None, names="dfnkit", quality=False, optimize=True,
         optimize_passes=None, optimize_gamma=None, allow_partial=False, allow_no_fractures=False,
         planarity_tol=None, project_to_plane=0.0, progress=None, warn=True, threads=0):
    """The two-scale mesh of a coarse mesh (``coarse`` path, else ``box`` (x0, y0, z0, x1, y1, z1)
    with ``cells`` (nx, ny, nz) of ``cell_type`` hex/tet/prism/pyramid, else the fractures'
    domain) with ``fractures`` (Fractures, a path, or a list of (n, 3) arrays) inserted, as
    `dfnconvert mesh` makes it, on ``threads`` worker threads (0: all cores; the same mesh for
    any count). Raises dfnkit.InputError with dfnconvert's messages; a fracture
    with no or a partial surface is an error unless allow_partial. Returns a dfnkit.Mesh."""
    fr = as_fractures(fractures, planarity_tol, project_to_plane)
    if box is not None:
        box = tuple(float(x) for x in box)
        if len(box) != 6:
            raise _dfnkit.InputError("box: expected six numbers (x0, y0, z0, x1, y1, z1), got %d" % len(box))
    coarse_path = "" if coarse is None else os.fspath(coarse)
    result, coarse_mesh, used = _dfnkit.mesh(
        fr._h if fr is not None else None, box, _triple(cells, "cells"), cell_type, coarse_path, int(pre_refine),
        limit or "", tol_dist, tol_angle, min_dihedral, names, quality, optimize, optimize_passes, optimize_gamma,
        allow_partial, allow_no_fractures, progress, int(threads))
    m = Mesh(result, coarse=Mesh(coarse_mesh), fractures=Fractures(used),
             parameters={"tol_dist": tol_dist, "tol_angle": tol_angle, "names": names, "limit": limit})
    if warn:
        for w in m.warnings:
            _warnings.warn(w, MeshWarning, stacklevel=2)
    return m


class CheckReport:
    """What `dfnconvert check` prints (``text``), ``ok``, and the two-scale report as a dict
    (``two_scale``: counts, per-fracture and per-intersection entries, problems, notes)."""

    def __init__(self, d):
        self.ok = d["ok"]
        self.mesh_ok = d["mesh_ok"]
        self.text = d["text"]
        self.two_scale = d["two_scale"]

    @property
    def problems(self):
        return self.two_scale["problems"] if self.two_scale else []

    def __bool__(self):
        return bool(self.ok)

    def __repr__(self):
        return "<dfnkit.CheckReport: %s>" % ("ok" if self.ok else "FAILED")


def check(mesh, fractures=None, coarse=None, two_scale=None, tol_dist=None, tol_angle=None, limit=None,
          names=None, min_gamma=None):
    """Checks a mesh (a dfnkit.Mesh or a path): validity, and with fractures, a coarse mesh or
    two_scale=True the two-scale contract. For a Mesh made by dfnkit.mesh, the fractures,
    coarse mesh, tolerances, names and limit it was made with are the defaults."""
    m = mesh if isinstance(mesh, Mesh) else read(mesh)
    p = m.parameters
    fr = as_fractures(fractures) if fractures is not None else m.fractures
    if coarse is None:
        co = m.coarse
    else:
        co = coarse if isinstance(coarse, Mesh) else read(coarse)
    if two_scale is None:
        two_scale = fr is not None or co is not None
    d = _dfnkit.check(m._h, fr._h if fr is not None else None, co._h if co is not None else None, bool(two_scale),
                      tol_dist if tol_dist is not None else p.get("tol_dist"),
                      tol_angle if tol_angle is not None else p.get("tol_angle"),
                      limit or p.get("limit") or "", names or p.get("names") or "dfnkit", min_gamma)
    return CheckReport(d)
