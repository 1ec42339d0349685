"""dfnkit.Fractures: a fracture list (from arrays, a file or the generator)."""
import json
import os

import numpy as np

from . import _dfnkit


class Fractures:
    """A fracture list held by C++. ``polygons`` are read-only (n, 3) float64 views of the
    corners as validated (repeated and collinear corners removed)."""

    def __init__(self, handle):
        self._h = handle

    @classmethod
    def from_arrays(cls, polygons, indices=None, planarity_tol=None, project_to_plane=0.0):
        """Fractures from a list of (n, 3) corner arrays, validated as a CSV file's rows would be
        (messages name "fractures:K" for polygons[K - 1]). indices default to 0, 1, ..."""
        arrays = [np.ascontiguousarray(p, dtype=np.float64) for p in polygons]
        idx = None if indices is None else [int(i) for i in indices]
        return cls(_dfnkit.fractures_from_arrays(arrays, idx, -1.0 if planarity_tol is None else planarity_tol,
                                                 project_to_plane))

    def __len__(self):
        return len(self._h)

    def __getitem__(self, k):
        if not 0 <= k < len(self):
            raise IndexError(k)
        return self._h.corners(k)

    @property
    def polygons(self):
        return [self._h.corners(k) for k in range(len(self))]

    @property
    def indices(self):
        return [self._h.index(k) for k in range(len(self))]

    @property
    def limits(self):
        return [self._h.limit(k) for k in range(len(self))]

    @property
    def material_ids(self):
        return [self._h.material_id(k) for k in range(len(self))]

    @property
    def domain(self):
        """(x0, y0, z0, x1, y1, z1) when the source gave one (a CSV's first row, a generator's domain)."""
        return self._h.domain()

    @property
    def warnings(self):
        return list(self._h.warnings())

    @property
    def report(self):
        """dfnkit.generate's report (counts, rejections by reason, P32 per family); {} otherwise."""
        text = self._h.generator_report_json()
        return json.loads(text) if text else {}

    def write(self, path):
        """Writes the list: .csv (PorePy, with the domain row) or .json (the thesis' form)."""
        self._h.write(str(path))

    def __repr__(self):
        return "<dfnkit.Fractures: %d fractures>" % len(self)


def read_fractures(path, format=None, planarity_tol=None, project_to_plane=0.0, renumber_duplicates=False):
    """Reads a fracture list (.csv, .json, .geo, .dat of dfnWorks; or format=...)."""
    return Fractures(_dfnkit.read_fractures(os.fspath(path), format or "",
                                            -1.0 if planarity_tol is None else planarity_tol,
                                            project_to_plane, renumber_duplicates))


def as_fractures(value, planarity_tol=None, project_to_plane=0.0):
    """Fractures from Fractures, a path, or a list of (n, 3) arrays."""
    if value is None or isinstance(value, Fractures):
        return value
    if isinstance(value, (str, os.PathLike)):
        return read_fractures(value, planarity_tol=planarity_tol, project_to_plane=project_to_plane)
    return Fractures.from_arrays(value, planarity_tol=planarity_tol, project_to_plane=project_to_plane)


def generate(families=None, domain=None, seed=None, min_distance=None, max_attempts=None, max_fractures=None,
             limit=None, params=None):
    """A stochastic network (`dfnconvert generate`): ``families`` are dicts with the keys of a
    parameter file's "families" entries (docs/dfnconvert.md, "generate"), added after those of
    the file ``params``; the other arguments override the file's. Returns Fractures (with the
    domain and ``.report``)."""
    over = {}
    if families is not None:
        over["families"] = list(families)
    if domain is not None:
        over["domain"] = [float(x) for x in domain]
    for key, value in (("seed", seed), ("min_distance", min_distance), ("max_attempts", max_attempts),
                       ("max_fractures", max_fractures), ("limit", limit)):
        if value is not None:
            over[key] = value
    return Fractures(_dfnkit.generate(os.fspath(params) if params is not None else "", json.dumps(over)))
