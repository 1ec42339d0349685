"""dfnkit.Mesh: a C++ mesh seen through NumPy views, its cells by type and its named groups."""
import json
from dataclasses import dataclass

import numpy as np

from . import _dfnkit

# dfnkit's cell types (dfn::CellType order) as meshio names them, with dimension and node count.
_MESHIO_NAMES = {"point": "vertex", "line": "line", "triangle": "triangle", "quadrangle": "quad",
                 "tetrahedron": "tetra", "hexahedron": "hexahedron", "prism": "wedge", "pyramid": "pyramid"}
CELL_TYPES = [(_MESHIO_NAMES[name], dim, nodes) for name, dim, nodes in _dfnkit.cell_type_names()]


@dataclass(frozen=True)
class Group:
    """A physical group: its cells (indices into all cells, as a .msh file lists them), the
    same as indices into ``mesh.cells[cell_type]`` (``elements``), and its nodes (sorted)."""
    name: str
    dim: int
    tag: int
    cell_type: str  # the type of its cells ("mixed" when several, "" when it has none)
    cells: np.ndarray
    elements: np.ndarray
    nodes: np.ndarray


class Mesh:
    """A mesh held by C++ (from dfnkit.mesh or dfnkit.read). Arrays are read-only NumPy views
    over the C++ vectors; each keeps the mesh alive, so they stay valid after the Mesh is gone."""

    def __init__(self, handle, coarse=None, fractures=None, parameters=None):
        self._h = handle
        self.coarse = coarse          # the coarse Mesh it refines (dfnkit.mesh), else None
        self.fractures = fractures    # the Fractures as meshed (dfnkit.mesh), else None
        self.parameters = parameters or {}  # tol_dist, tol_angle, names, limit of dfnkit.mesh
        self._blocks = None
        self._groups = None

    # --- raw arrays (views) ---
    @property
    def points(self):
        """(N, 3) float64 node coordinates."""
        return self._h.nodes()

    @property
    def cell_types(self):
        """(M,) uint8, dfnkit's cell type of each cell (index into dfnkit._mesh.CELL_TYPES)."""
        return self._h.cell_types()

    @property
    def cell_offsets(self):
        """(M + 1,) int64: cell c has nodes cell_nodes[cell_offsets[c]:cell_offsets[c + 1]]."""
        return self._h.cell_offsets()

    @property
    def cell_nodes(self):
        return self._h.cell_nodes()

    @property
    def cell_physical(self):
        """(M,) int32 physical tag of each cell (0: none)."""
        return self._h.cell_physical()

    @property
    def cell_entity(self):
        """(M,) int32 elementary entity tag of each cell (coarse element + 1 for volume cells)."""
        return self._h.cell_entity()

    # --- by type ---
    def _block_table(self):
        if self._blocks is None:
            present = set(np.unique(self.cell_types).tolist())
            blocks = []
            for t, (name, _, _) in enumerate(CELL_TYPES):
                if t in present:
                    conn, first, cells = self._h.cell_block(t)
                    blocks.append((first if first >= 0 else int(cells[0]), name, (conn, first, cells)))
            # in the order of their first cell: the file's (tetrahedra first for dfnkit.mesh)
            self._blocks = {name: block for _, name, block in sorted(blocks)}
        return self._blocks

    @property
    def cells(self):
        """dict meshio cell type name -> (K, n) int64 node indices. A view when the cells of that
        type are consecutive (always so for dfnkit.mesh's output), else a copy."""
        return {name: b[0] for name, b in self._block_table().items()}

    def cell_indices(self, cell_type):
        """Indices (into all cells) of the cells of ``cell_type``, in the order of cells[cell_type]."""
        conn, first, cells = self._block_table()[cell_type]
        return np.arange(first, first + cells, dtype=np.int64) if first >= 0 else cells

    def _per_type(self, array, cell_type):
        conn, first, cells = self._block_table()[cell_type]
        return array[first:first + cells] if first >= 0 else array[cells]

    def _empty(self, n):
        return np.zeros((0, n), dtype=np.int64)

    @property
    def tetrahedra(self):
        """(T, 4) int64 node indices of the tetrahedra."""
        return self.cells.get("tetra", self._empty(4))

    @property
    def triangles(self):
        return self.cells.get("triangle", self._empty(3))

    @property
    def lines(self):
        return self.cells.get("line", self._empty(2))

    @property
    def coarse_ids(self):
        """(T,) int64 coarse element of each tetrahedron (0-based; a view when the mesh stores them,
        else entity tag - 1 as .msh carries it)."""
        if "tetra" not in self._block_table():
            return np.zeros(0, dtype=np.int64)
        stored = self._h.cell_coarse_id()
        if stored.size == self.cell_types.size:
            return self._per_type(stored, "tetra")
        return self._per_type(self.cell_entity, "tetra").astype(np.int64) - 1

    # --- groups ---
    @property
    def groups(self):
        """dict name -> Group, for every named physical group (fracture_<i>, intersection_<i>_<j>,
        domain_boundary, ...)."""
        if self._groups is None:
            self._groups = {}
            types = self.cell_types
            offsets, nodes = self.cell_offsets, self.cell_nodes
            for dim, tag, name, cells in self._h.groups():
                kinds = np.unique(types[cells])
                ctype = "" if kinds.size == 0 else (CELL_TYPES[int(kinds[0])][0] if kinds.size == 1 else "mixed")
                if ctype in ("", "mixed"):
                    elements = np.zeros(0, dtype=np.int64)
                else:
                    conn, first, all_cells = self._block_table()[ctype]
                    elements = cells - first if first >= 0 else np.searchsorted(all_cells, cells)
                if cells.size:
                    sel = np.concatenate([np.arange(offsets[c], offsets[c + 1]) for c in cells]) \
                        if ctype in ("", "mixed") else (offsets[cells][:, None] + np.arange(CELL_TYPES[int(kinds[0])][2])).ravel()
                    group_nodes = np.unique(nodes[sel])
                else:
                    group_nodes = np.zeros(0, dtype=np.int64)
                self._groups[name or "%d:%d" % (dim, tag)] = Group(name, dim, tag, ctype, cells, elements, group_nodes)
        return self._groups

    @property
    def stats(self):
        """The mesher's stats (as `dfnconvert mesh --stats` writes them, without read/write times);
        {} for a mesh read from a file."""
        text = self._h.stats_json()
        return json.loads(text) if text else {}

    @property
    def warnings(self):
        return list(self._h.warnings())

    # --- output ---
    def write(self, path, format=None, binary=False, ascii=False):
        """Writes through dfnkit's writers: .msh (4.1; format="msh22" for 2.2), .vtu, .exo."""
        self._h.write(str(path), format or "", binary, ascii)

    def to_meshio(self, cell_sets=False):
        """A meshio.Mesh with the cells by type, cell_data gmsh:physical, gmsh:geometrical and
        coarse_id (-1 off the volume cells), field_data name -> [tag, dim] (as meshio's Gmsh
        reader gives them) and, with cell_sets=True, the groups as cell sets."""
        import meshio
        blocks = self._block_table()
        names = list(blocks)
        cells = [(n, np.asarray(blocks[n][0])) for n in names]
        stored = self._h.cell_coarse_id()
        coarse = stored if stored.size == self.cell_types.size else np.where(
            np.isin(self.cell_types, [t for t, c in enumerate(CELL_TYPES) if c[1] == 3]),
            self.cell_entity.astype(np.int64) - 1, -1)
        cell_data = {"gmsh:physical": [np.asarray(self._per_type(self.cell_physical, n)) for n in names],
                     "gmsh:geometrical": [np.asarray(self._per_type(self.cell_entity, n)) for n in names],
                     "coarse_id": [np.asarray(self._per_type(coarse, n)) for n in names]}
        field_data = {g.name: np.array([g.tag, g.dim]) for g in self.groups.values() if g.name}
        sets = None
        if cell_sets:
            sets = {g.name: [g.elements if g.cell_type == n else np.zeros(0, dtype=np.int64) for n in names]
                    for g in self.groups.values() if g.name}
        return meshio.Mesh(np.asarray(self.points), cells, cell_data=cell_data, field_data=field_data,
                           cell_sets=sets)

    def __repr__(self):
        counts = ", ".join("%d %s" % (b[0].shape[0], n) for n, b in self._block_table().items())
        return "<dfnkit.Mesh: %d points, %s, %d groups>" % (self.points.shape[0], counts, len(self.groups))


def read(path):
    """Reads a mesh with dfnkit's readers (.msh 2.2/4.1, .vtu, .exo; detected from the content)."""
    return Mesh(_dfnkit.read_mesh(str(path)))
