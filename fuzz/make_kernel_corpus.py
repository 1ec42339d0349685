#!/usr/bin/env python3
"""Writes the seed corpus of kernel_fuzz (fuzz/corpus/kernel/) in the byte format that
fuzz/kernel_fuzz.cpp decodes (see fuzz/README.md). Deterministic: running it again gives the
same files. It also writes hand-made reproducers of findings (crash-*); other files there,
such as minimised reproducers that libFuzzer found (crash-fuzz_*), are left alone.

    python3 fuzz/make_kernel_corpus.py [output_dir]
"""

import math
import os
import struct
import sys

RAW, SMALLINT, DYADIC, NEARPLANE, MIXED = range(5)


def u8(v):
    return struct.pack("<B", v & 0xFF)


def i8(v):
    assert -128 <= v <= 127, v
    return struct.pack("<b", v)


def i16(v):
    return struct.pack("<h", v)


def f64(v):
    return struct.pack("<d", v)


def f64_bits(bits):
    return struct.pack("<Q", bits)


class Input:
    """Builds one input: mode, corner count, header, corners, then queries."""

    def __init__(self, mode, corners, header=b""):
        self.mode = mode
        self.n = len(corners)
        assert 3 <= self.n <= 8
        self.data = u8(mode) + u8(self.n - 3) + header + b"".join(corners)

    def add(self, kind, *parts):
        self.data += u8(kind) + b"".join(parts)
        return self

    def bytes(self):
        return self.data


# Point encoders, one per mode.
def p_raw(x, y, z):
    return f64(x) + f64(y) + f64(z)


def p_int(x, y, z):
    return i8(x) + i8(y) + i8(z)


def dy(num, delta=0):
    """A dyadic coordinate num * 2^(base + delta); delta in -16..15."""
    return i16(num) + i8(delta * 8)


def p_dy(*coords):
    return b"".join(dy(*c) if isinstance(c, tuple) else dy(c) for c in coords)


def np_header(a, b, c, scale=0, extreme=False, generator=False, radius=8, phase=0):
    """Near-plane header: the plane base + s (b - a) + t (c - a), scaled by 2^scale, or by
    2^(16 scale) when extreme (to reach the subnormal and overflow ranges); scale in -64..63."""
    assert -64 <= scale <= 63
    e = (scale * 2 + 1) if extreme else (scale * 2)
    return (b"".join(i8(v) for v in a + b + c) + i8(e) + u8(1 if generator else 0) +
            u8(radius - 8) + u8(phase))


def pert(axis=0, steps=0):
    """One perturbation byte: none when steps is None, else steps ulps (-4..3) on axis."""
    if steps is None:
        return u8(0)
    return u8(0x80 | (((steps + 4) & 7) << 2) | axis)


def p_np(s8, t8, perturb=None):
    """A near-plane point with s = s8 / 8, t = t8 / 8."""
    return i8(s8) + i8(t8) + (pert(*perturb) if perturb else u8(0))


def p_mixed(*coords):
    """Mixed mode: each coordinate is ('raw', x) | ('int', v) | ('dy', num, delta)."""
    out = b""
    for c in coords:
        if c[0] == "raw":
            out += u8(RAW) + f64(c[1])
        elif c[0] == "rawbits":
            out += u8(RAW) + f64_bits(c[1])
        elif c[0] == "int":
            out += u8(SMALLINT) + i8(c[1])
        else:
            out += u8(DYADIC) + dy(c[1], c[2] if len(c) > 2 else 0)
    return out


# Query kinds (first byte of a query, modulo 11).
Q_POINT, Q_SEGMENT, Q_CORNER, Q_EDGEPT, Q_THROUGH, Q_FROM_FEATURE, Q_FEATURES, Q_SHORT, \
    Q_DIHEDRAL_EDGE, Q_DIHEDRAL, Q_PAIR = range(11)


def pair(*corners, tol=0):
    """A second polygon: each corner ('pt', encoded point) or ('feat', feature bytes)."""
    out = u8(len(corners) - 3)
    for kind, payload in corners:
        out += (u8(0) + payload) if kind == "pt" else (u8(1) + payload)
    return out + u8(tol)


def corner_sel(k, perturb=None):
    """Feature selector for corner k (then the perturbation byte, when asked for)."""
    return u8((k << 1) | 1) + (b"" if perturb is False else (pert(*perturb) if perturb else u8(0)))


def edge_sel(k, sixteenths, perturb=None):
    return u8(k << 1) + u8(sixteenths) + (b"" if perturb is False else
                                         (pert(*perturb) if perturb else u8(0)))


def through(feature_no_pert, e, d, m=0, ps=None, pt=None, tol=0):
    """A rib x + dir, x - (1 + m) dir through a feature x, dir = d * 2^e."""
    return (feature_no_pert + i8(e * 4) + b"".join(i8(v) for v in d) + u8(m) +
            (pert(*ps) if ps else u8(0)) + (pert(*pt) if pt else u8(0)) + u8(tol))


def corpus():
    files = {}

    # --- small integers: squares, triangles, a pentagon; all query kinds.
    sq = [p_int(0, 0, 0), p_int(10, 0, 0), p_int(10, 10, 0), p_int(0, 10, 0)]
    x = Input(SMALLINT, sq)
    x.add(Q_POINT, p_int(5, 5, 0)).add(Q_POINT, p_int(5, 5, 3)).add(Q_POINT, p_int(10, 5, 0))
    x.add(Q_POINT, p_int(20, 5, -1)).add(Q_CORNER, corner_sel(2))
    x.add(Q_SEGMENT, p_int(5, 5, -5), p_int(5, 5, 5), u8(0))
    x.add(Q_SEGMENT, p_int(0, 0, -5), p_int(0, 0, 5), u8(40))
    x.add(Q_SEGMENT, p_int(5, 0, -1), p_int(5, 0, 7), u8(64))
    x.add(Q_SEGMENT, p_int(1, 1, 0), p_int(20, 20, 0), u8(0))
    x.add(Q_SEGMENT, p_int(3, 4, 0), p_int(3, 4, 9), u8(128))
    files["int_square_basic"] = x

    x = Input(SMALLINT, sq)
    for k in range(4):
        x.add(Q_THROUGH, through(corner_sel(k, False), 0, (1, 2, 3), m=k))
        x.add(Q_THROUGH, through(edge_sel(k, 8, False), 0, (-1, 1, 5), m=0, tol=30))
    files["int_square_through_features"] = x

    x = Input(SMALLINT, sq)
    x.add(Q_FEATURES, corner_sel(0), corner_sel(2), u8(0))
    x.add(Q_FEATURES, edge_sel(1, 4), edge_sel(3, 12), u8(10))
    x.add(Q_FROM_FEATURE, corner_sel(1), p_int(3, 3, 9), u8(200))
    x.add(Q_FROM_FEATURE, edge_sel(2, 5), p_int(-3, 3, -9), u8(1))
    x.add(Q_EDGEPT, edge_sel(0, 3, (2, 1)))
    x.add(Q_SHORT, p_int(4, 4, 0), u8(0x80 | (5 << 2) | 2), pert(2, -1), u8(0))
    files["int_square_coplanar_and_features"] = x

    tilted = [p_int(0, 0, 0), p_int(12, 3, 4), p_int(9, 15, 8), p_int(-3, 12, 4)]
    x = Input(SMALLINT, tilted)
    x.add(Q_POINT, p_int(4, 7, 4)).add(Q_SEGMENT, p_int(4, 7, -10), p_int(4, 7, 20), u8(5))
    for k in range(4):
        x.add(Q_THROUGH, through(corner_sel(k, False), 0, (2, -1, 3), m=1))
        x.add(Q_THROUGH, through(edge_sel(k, 8, False), 0, (2, -1, 3), m=0))
    files["int_tilted_quad"] = x

    tri = [p_int(-50, -40, 7), p_int(60, -10, 7), p_int(0, 70, 7)]
    x = Input(SMALLINT, tri)
    x.add(Q_SEGMENT, p_int(0, 0, 0), p_int(0, 0, 14), u8(64))
    x.add(Q_SEGMENT, p_int(-50, -40, 0), p_int(-50, -40, 20), u8(0))
    x.add(Q_DIHEDRAL_EDGE, u8(0), p_int(0, 0, 30), p_int(1, 2, -30), corner_sel(2))
    files["int_triangle"] = x

    penta = [p_int(10, 0, 1), p_int(3, 9, 1), p_int(-8, 6, 1), p_int(-8, -6, 1), p_int(3, -9, 1)]
    x = Input(SMALLINT, penta)
    for k in range(5):
        x.add(Q_CORNER, corner_sel(k, (k % 3, 1)))
        x.add(Q_THROUGH, through(corner_sel(k, False), 0, (0, 0, 1), m=0))
    files["int_pentagon"] = x

    # Rejected polygons (each defect) with dihedral queries, which run anyway.
    files["int_reject_repeated"] = Input(SMALLINT, [p_int(0, 0, 0), p_int(0, 0, 0), p_int(1, 0, 0)]) \
        .add(Q_DIHEDRAL, p_int(0, 0, 0), p_int(0, 0, 1), p_int(1, 0, 0), p_int(0, 1, 0),
             p_int(-1, 0, 5), p_int(1, 0, -3))
    files["int_reject_collinear"] = Input(SMALLINT, [p_int(0, 0, 0), p_int(1, 1, 1), p_int(2, 2, 2),
                                                     p_int(0, 5, 0)])
    files["int_reject_nonconvex"] = Input(SMALLINT, [p_int(0, 0, 0), p_int(10, 0, 0), p_int(2, 2, 0),
                                                     p_int(0, 10, 0)])
    files["int_reject_star"] = Input(SMALLINT, [p_int(0, 10, 0), p_int(6, -8, 0), p_int(-10, 3, 0),
                                                p_int(10, 3, 0), p_int(-6, -8, 0)])
    files["int_reject_nonplanar"] = Input(SMALLINT, [p_int(0, 0, 0), p_int(10, 0, 0), p_int(10, 10, 1),
                                                     p_int(0, 10, 0)])

    # Dihedral orders: faces around an axis, in and off the reference plane.
    x = Input(SMALLINT, sq)
    x.add(Q_DIHEDRAL, p_int(0, 0, 0), p_int(0, 0, 5), p_int(1, 0, 0), p_int(0, 1, 3),
          p_int(-1, 0, 1), p_int(0, -2, 9))
    x.add(Q_DIHEDRAL, p_int(0, 0, 0), p_int(0, 0, 5), p_int(1, 0, 0), p_int(3, 0, 1),
          p_int(-1, 0, -1), p_int(1, 1, 0))
    x.add(Q_DIHEDRAL, p_int(1, 2, 3), p_int(4, 6, 8), p_int(0, 0, 1), p_int(7, 10, 13),
          p_int(1, 2, 4), p_int(2, 2, 3))
    x.add(Q_DIHEDRAL_EDGE, u8(1), p_int(10, 5, 3), p_int(10, 5, -3), edge_sel(2, 8))
    files["int_dihedral"] = x

    # --- pairs of polygons (intersect_polygons, find_polygon_contact).
    x = Input(SMALLINT, sq)
    # crossing: a vertical square through the middle
    x.add(Q_PAIR, pair(("pt", p_int(5, -5, -5)), ("pt", p_int(5, 15, -5)), ("pt", p_int(5, 15, 5)),
                       ("pt", p_int(5, -5, 5))))
    # T-termination: a vertical square standing on the first one
    x.add(Q_PAIR, pair(("pt", p_int(2, 2, 0)), ("pt", p_int(8, 2, 0)), ("pt", p_int(8, 2, 6)),
                       ("pt", p_int(2, 2, 6)), tol=10))
    # touching at a corner, along an edge, and coplanar overlaps
    x.add(Q_PAIR, pair(("feat", corner_sel(2)), ("pt", p_int(20, 10, 0)), ("pt", p_int(10, 10, 9))))
    x.add(Q_PAIR, pair(("feat", corner_sel(1)), ("feat", corner_sel(2)), ("pt", p_int(15, 5, 4))))
    x.add(Q_PAIR, pair(("pt", p_int(5, 5, 0)), ("pt", p_int(15, 5, 0)), ("pt", p_int(15, 15, 0)),
                       ("pt", p_int(5, 15, 0))))
    x.add(Q_PAIR, pair(("feat", corner_sel(0)), ("feat", corner_sel(1)), ("feat", corner_sel(2)),
                       ("feat", corner_sel(3))))
    x.add(Q_PAIR, pair(("feat", edge_sel(0, 8)), ("feat", edge_sel(1, 8)), ("feat", edge_sel(2, 8)),
                       ("feat", edge_sel(3, 8))))
    # parallel, one apart; and a near miss within tolerance
    x.add(Q_PAIR, pair(("pt", p_int(0, 0, 1)), ("pt", p_int(10, 0, 1)), ("pt", p_int(10, 10, 1)), tol=200))
    x.add(Q_PAIR, pair(("pt", p_int(11, 2, -3)), ("pt", p_int(11, 8, -3)), ("pt", p_int(11, 5, 4)), tol=255))
    files["int_square_pairs"] = x

    hdr = np_header((0, 0, 0), (17, -5, 3), (2, 19, -7), generator=True, radius=90, phase=9)
    x = Input(NEARPLANE, [pert(i % 3, 1) if i % 2 else u8(0) for i in range(6)], header=hdr)
    x.add(Q_PAIR, pair(("feat", corner_sel(0, (0, 1))), ("feat", corner_sel(2, (1, -1))),
                       ("feat", corner_sel(4, (2, 2))), tol=3))
    x.add(Q_PAIR, pair(("pt", p_np(0, 0, (2, 3))), ("pt", p_np(30, 0)), ("pt", p_np(0, 30, (0, -2))),
                       ("pt", p_np(-30, -30)), tol=1))
    x.add(Q_PAIR, pair(("feat", edge_sel(0, 8, (2, 1))), ("pt", p_np(3, 3, (2, -4))),
                       ("feat", edge_sel(3, 8, (1, 1))), tol=0))
    files["nearplane_hexagon_pairs"] = x

    # --- raw doubles: subnormal, huge, signed zeros, NaN and infinity.
    tiny = 2.0 ** -1074
    x = Input(RAW, [p_raw(0, 0, 0), p_raw(tiny * 10, 0, 0), p_raw(0, tiny * 10, tiny)])
    x.add(Q_POINT, p_raw(tiny, tiny, 0)).add(Q_POINT, p_raw(tiny, tiny, tiny))
    x.add(Q_SEGMENT, p_raw(tiny * 3, tiny * 2, -tiny), p_raw(tiny * 3, tiny, tiny * 5), u8(3))
    files["raw_subnormal_triangle"] = x

    big = 1e300
    x = Input(RAW, [p_raw(-big, -big, 0), p_raw(big, -big, 0), p_raw(big, big, 0), p_raw(-big, big, 0)])
    x.add(Q_POINT, p_raw(0, 0, 1e-300)).add(Q_SEGMENT, p_raw(0.5, 0.25, -big), p_raw(0.5, 0.25, big), u8(9))
    x.add(Q_THROUGH, through(corner_sel(0, False), 31, (1, 1, 1), m=1))
    files["raw_huge_square"] = x

    # Distances overflow to infinity here (accepted all the same).
    s = 1e160
    x = Input(RAW, [p_raw(0, 0, 0), p_raw(s, 0, 0), p_raw(0, s, 0)])
    x.add(Q_SEGMENT, p_raw(1e150, 1e150, -1e300), p_raw(1e150, 1e150, 1e300), u8(0))
    files["raw_huge_triangle"] = x

    x = Input(RAW, [p_raw(1e100, 2e99, 3e98), p_raw(-1e101, 5e100, 1e99), p_raw(2e100, -7e100, 4e100)])
    x.add(Q_SEGMENT, p_raw(0, 0, 0), p_raw(1e102, 1e102, 1e102), u8(1))
    x.add(Q_POINT, p_raw(1e-97, 1e-97, 1e-97))
    files["raw_filter_bounds"] = x

    x = Input(RAW, [p_raw(-0.0, 0.0, -0.0), p_raw(1, -0.0, 0), p_raw(0, 1, -0.0)])
    x.add(Q_POINT, p_raw(-0.0, -0.0, -0.0)).add(Q_SEGMENT, p_raw(0.25, 0.25, -0.0), p_raw(0.25, 0.25, 1), u8(0))
    files["raw_signed_zeros"] = x

    x = Input(RAW, [p_raw(float("nan"), 0, 0), p_raw(1, 0, 0), p_raw(0, 1, 0)])
    x.add(Q_DIHEDRAL, p_raw(0, 0, 0), p_raw(1, 0, 0), p_raw(0, float("inf"), 0), p_raw(0, 1, 1),
          p_raw(0, -1, 1), p_raw(0, 1, -1))
    files["raw_nan_corner"] = x

    x = Input(RAW, [p_raw(0.1, 0.2, 0.3), p_raw(0.7, 0.1, 0.3), p_raw(0.5, 0.9, 0.3000000000000001),
                    p_raw(0.05, 0.6, 0.3)])
    x.add(Q_POINT, p_raw(0.3, 0.4, 0.3)).add(Q_SEGMENT, p_raw(0.3, 0.4, 0), p_raw(0.3, 0.4, 1), u8(100))
    files["raw_decimal_quad"] = x

    # --- dyadic rationals around a base exponent (here 2^-60 and 2^+300).
    x = Input(DYADIC, [p_dy(0, 0, 0), p_dy(4096, 0, 0), p_dy(4096, 4096, 1), p_dy(0, 4096, 1)],
              header=i8(-20))
    x.add(Q_POINT, p_dy(1024, 1024, 0)).add(Q_SEGMENT, p_dy(3, 5, (-7, 2)), p_dy(3, 5, (9, 3)), u8(50))
    for k in range(4):
        x.add(Q_THROUGH, through(corner_sel(k, False), -15, (1, -1, 3), m=2))
    files["dyadic_small_quad"] = x

    x = Input(DYADIC, [p_dy((1, 0), (0, 0), (0, 0)), p_dy((3, 1), (1, -2), (0, 0)),
                       p_dy((5, -1), (7, 3), (2, 4))], header=i8(100))
    x.add(Q_SEGMENT, p_dy(1, 1, (-5, 1)), p_dy(2, 3, (5, 1)), u8(90)).add(Q_POINT, p_dy(1, 2, 3))
    files["dyadic_large_triangle"] = x

    x = Input(DYADIC, [p_dy((-32768, -16), 0, 0), p_dy((32767, 15), 0, 0), p_dy(0, (32767, 15), (1, -16))],
              header=i8(-100))
    x.add(Q_SEGMENT, p_dy(1, 1, (-1, 0)), p_dy(1, 1, (1, 0)), u8(255))
    files["dyadic_tiny_range"] = x

    # --- near-coplanar: exact plane points perturbed by a few ulps.
    hdr = np_header((1, 2, 3), (41, 7, -5), (-3, 37, 11))
    corners = [p_np(0, 0), p_np(8, 0, (0, 1)), p_np(8, 8, (2, -1)), p_np(0, 8)]
    x = Input(NEARPLANE, corners, header=hdr)
    x.add(Q_POINT, p_np(4, 4)).add(Q_POINT, p_np(4, 4, (2, 1))).add(Q_POINT, p_np(4, 4, (2, -1)))
    x.add(Q_POINT, p_np(8, 4, (1, 2)))
    x.add(Q_SEGMENT, p_np(4, 4, (2, -3)), p_np(4, 4, (2, 3)), u8(2))
    x.add(Q_SEGMENT, p_np(0, 0, (0, -1)), p_np(8, 8, (0, 1)), u8(0))
    x.add(Q_SHORT, p_np(4, 4), u8(0x80 | (3 << 2) | 2), pert(0, 1), u8(0))
    files["nearplane_perturbed_quad"] = x

    for n, radius, phase, scale, extreme in [(3, 40, 0, 0, False), (4, 60, 32, 0, False),
                                             (5, 90, 17, -3, False), (6, 120, 200, 10, False),
                                             (8, 200, 5, 0, False), (4, 60, 0, -64, True),
                                             (5, 90, 3, 62, True), (6, 80, 77, -60, False)]:
        hdr = np_header((0, 0, 0), (17, -5, 3), (2, 19, -7), scale=scale, extreme=extreme,
                        generator=True, radius=radius, phase=phase)
        corners = [pert(i % 3, (i % 7) - 4) if i % 2 else pert(steps=None) for i in range(n)]
        x = Input(NEARPLANE, corners, header=hdr)
        x.add(Q_POINT, p_np(1, 1)).add(Q_CORNER, corner_sel(1, (1, 1)))
        x.add(Q_SEGMENT, p_np(2, -1, (2, -2)), p_np(2, -1, (2, 2)), u8(4))
        x.add(Q_THROUGH, through(corner_sel(0, False), -2, (1, 3, -2), m=0))
        x.add(Q_THROUGH, through(edge_sel(1, 8, False), -2, (1, 3, -2), m=1))
        x.add(Q_FEATURES, corner_sel(0, (0, 1)), corner_sel(2, (2, -1)), u8(7))
        x.add(Q_DIHEDRAL_EDGE, u8(0), p_np(1, 2, (0, 1)), p_np(-1, 2), edge_sel(2, 4))
        tag = "extreme" if extreme else "scale"
        files[f"nearplane_convex_n{n}_{tag}{scale}"] = x

    # Ribs along the projection axis (z here) through the input corners and edge points of a
    # polygon whose corners are perturbed: they pass exactly through the lifted corners.
    hdr = np_header((0, 0, 0), (17, -5, 3), (2, 19, -7), generator=True, radius=70, phase=40)
    x = Input(NEARPLANE, [pert(2, (i % 7) - 4) for i in range(5)], header=hdr)
    for k in range(5):
        x.add(Q_THROUGH, through(corner_sel(k, False), 0, (0, 0, 1), m=k % 3))
        x.add(Q_THROUGH, through(edge_sel(k, 8, False), -3, (0, 0, 5), m=1, tol=20))
    files["nearplane_lifted_corner_ribs"] = x

    hdr = np_header((0, 0, 0), (1, 0, 0), (0, 1, 0), generator=True, radius=100)
    x = Input(NEARPLANE, [u8(0)] * 4, header=hdr)
    x.add(Q_SEGMENT, p_np(1, 1, (2, -1)), p_np(1, 1, (2, 1)), u8(0))
    x.add(Q_DIHEDRAL, p_np(0, 0), p_np(8, 0), p_np(0, 8), p_np(3, 5, (2, 1)), p_np(3, 5, (2, -1)),
          p_np(-3, -5))
    files["nearplane_axis_aligned"] = x

    # --- mixed: each coordinate decoded its own way.
    x = Input(MIXED, [p_mixed(("int", 0), ("raw", 1e-310), ("dy", 5, 3)),
                      p_mixed(("int", 100), ("int", -3), ("raw", 0.5)),
                      p_mixed(("raw", 3.25), ("int", 90), ("dy", -7, -2))], header=i8(-2))
    x.add(Q_POINT, p_mixed(("int", 30), ("int", 30), ("raw", 0.0)))
    x.add(Q_SEGMENT, p_mixed(("int", 30), ("int", 30), ("int", -9)),
          p_mixed(("int", 30), ("int", 30), ("int", 9)), u8(77))
    files["mixed_triangle"] = x

    x = Input(MIXED, [p_mixed(("rawbits", 0x7FF0000000000000), ("int", 0), ("int", 0)),
                      p_mixed(("int", 1), ("int", 0), ("int", 0)),
                      p_mixed(("int", 0), ("rawbits", 1), ("int", 0))], header=i8(0))
    x.add(Q_DIHEDRAL, p_mixed(("int", 0), ("int", 0), ("int", 0)),
          p_mixed(("rawbits", 1), ("int", 0), ("int", 0)),
          p_mixed(("int", 0), ("int", 1), ("int", 0)),
          p_mixed(("int", 0), ("int", -1), ("rawbits", 1)),
          p_mixed(("int", 0), ("int", 1), ("rawbits", 0x8000000000000001)),
          p_mixed(("int", 0), ("int", -1), ("int", 0)))
    files["mixed_inf_and_subnormal_dihedral"] = x

    files.update(reproducers())
    return files


def reproducers():
    """Hand-made minimal inputs of the findings (named crash-*, like libFuzzer's)."""
    files = {}
    # round_to_nearest rounds twice for subnormal results (MPFR to 53 bits, then to the
    # subnormal grid): x = (1/2 + 2^-54) 2^-1074 comes out 0 instead of 2^-1074.
    x = Input(RAW, [p_raw(0, 0, 0), p_raw(1, 0, 0), p_raw(0, 1, 0)])
    x.add(Q_SEGMENT, p_raw(0, 0, -(1 + 2.0 ** -52)), p_raw(2.0 ** -1074, 0, 1), u8(0))
    files["crash-rib_plane_subnormal_double_rounding"] = x
    # The inexact unit normal overflows (|n|^2 > 1e308) and becomes (0, 0, 0): the planarity
    # test passes every corner, so a quad with a corner 19% of its diameter off the plane is
    # accepted; the projection axis is then the first non-zero one, not the largest.
    s = 1e80
    files["crash-huge_nonplanar_quad_accepted"] = Input(
        RAW, [p_raw(0, 0, 0), p_raw(s, 0.1 * s, 0), p_raw(s, 0.4 * s, s), p_raw(0, 0, s)])
    # The inexact distance to the line AB underflows to 0: a proper triangle is rejected as
    # "all corners lie on one line".
    s = 1e-170
    files["crash-tiny_triangle_rejected_degenerate"] = Input(
        RAW, [p_raw(0, 0, 0), p_raw(s, 0, 0), p_raw(0, s, 0)])
    return files


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "corpus", "kernel")
    os.makedirs(out, exist_ok=True)
    files = corpus()
    for name, inp in sorted(files.items()):
        with open(os.path.join(out, name), "wb") as f:
            f.write(inp.bytes())
    print(f"wrote {len(files)} seed inputs to {out}")


if __name__ == "__main__":
    main()
