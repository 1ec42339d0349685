"""Renders the page `dfnconvert report` writes in headless Chromium, the way a user opens it,
and checks that the picture is not blank. First the page is read as XML (xml.etree): one
view and two histograms, as many polygons in the view as the fracture triangles it says it
draws, each inside its viewBox. Then the screenshot (a PNG, decoded here with zlib and
numpy) must have many non-white pixels and many colours, and saturated ones (the fracture
view and the bars; text is grey), where a blank page of the same size has none; and the
view alone, on a page of its size, must be mostly fracture colours in many hues.

usage: report_render.py DFNCONVERT DATA_DIR SCRATCH_DIR
Exit status 77 (skipped) only when chromium is not installed (CI installs it:
scripts/install-deps.sh).
"""
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

import numpy as np

SVG = "{http://www.w3.org/2000/svg}"
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        sys.exit("failed: " + " ".join(cmd))
    return r


def read_png(path):
    """The pixels of an 8-bit RGB or RGBA PNG as an array of shape (h, w, channels)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit("not a PNG: " + path)
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    w, h, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        sys.exit("unsupported PNG (depth %d, colour type %d, interlace %d)" % (depth, colour, interlace))
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = w * bpp
    out = np.zeros((h, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(h):  # PNG filters (RFC 2083, 6.3)
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        elif f == 1:  # Sub: a running sum per channel
            cur = (np.cumsum(line.reshape(-1, bpp), axis=0) & 255).reshape(-1)
        else:  # Average or Paeth: byte by byte
            cur, lb, pb = bytearray(stride), line.tolist(), prev.tolist()
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b = pb[i]
                if f == 3:
                    cur[i] = (lb[i] + ((a + b) >> 1)) & 255
                else:
                    c = pb[i - bpp] if i >= bpp else 0
                    p = a + b - c
                    pa, pbb, pc = abs(p - a), abs(p - b), abs(p - c)
                    cur[i] = (lb[i] + (a if pa <= pbb and pa <= pc else b if pbb <= pc else c)) & 255
            cur = np.frombuffer(bytes(cur), dtype=np.uint8).astype(np.int32)
        out[y] = cur
        prev = cur
    return out.reshape(h, w, bpp)


def measures(png):
    rgb = png[:, :, :3].astype(np.int32)
    non_white = int(np.count_nonzero(rgb.min(axis=2) < 245))
    colours = len(np.unique(rgb.reshape(-1, 3), axis=0))
    saturated = int(np.count_nonzero(rgb.max(axis=2) - rgb.min(axis=2) > 60))
    return rgb.shape[0] * rgb.shape[1], non_white, colours, saturated


def hue_bins(rgb):
    """Hue bins of 10 degrees holding more than 300 of the pixels `rgb` (n x 3)."""
    r, g, b = (rgb[:, k].astype(float) for k in range(3))
    mx, mn = rgb.max(axis=1).astype(float), rgb.min(axis=1).astype(float)
    d = np.maximum(mx - mn, 1)
    h = np.where(mx == r, (g - b) / d % 6, np.where(mx == g, (b - r) / d + 2, (r - g) / d + 4)) * 60
    counts = np.bincount((h // 10).astype(int) % 36, minlength=36)
    return int(np.count_nonzero(counts > 300))


def screenshot(chromium, html, png, profile, size="1200,1600"):
    if os.path.exists(png):
        os.remove(png)
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--user-data-dir=" + profile,
           "--screenshot=" + png, "--window-size=" + size, "file://" + os.path.abspath(html)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    if not os.path.exists(png):
        print(r.stdout, r.stderr)
        sys.exit("chromium wrote no screenshot: " + " ".join(cmd))
    return read_png(png)


def check_page(path):
    root = ET.parse(path).getroot()  # the page is well-formed XML, or this throws
    svgs = list(root.iter(SVG + "svg"))
    views = [s for s in svgs if s.get("class") == "view"]
    hists = [s for s in svgs if s.get("class") == "histogram"]
    check(len(views) == 1 and len(hists) == 2, "one view and two histograms (%d, %d)" % (len(views), len(hists)))
    view = views[0]
    polygons = list(view.iter(SVG + "polygon"))
    check(len(polygons) == int(view.get("data-triangles")) > 0,
          "the view draws its %s triangles (%d polygons)" % (view.get("data-triangles"), len(polygons)))
    _, _, w, h = (float(v) for v in view.get("viewBox").split())
    inside = all(0 <= float(x) <= w and 0 <= float(y) <= h
                 for p in polygons for x, y in (xy.split(",") for xy in p.get("points").split()))
    check(inside, "every polygon inside the viewBox")
    counts = [int(r.get("data-count")) for r in hists[0].iter(SVG + "rect") if r.get("data-count") is not None]
    check(len(counts) == 40 and sum(counts) > 0, "gamma histogram: 40 bars, %d tetrahedra" % sum(counts))


def main():
    dfnconvert, data, scratch = sys.argv[1:4]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("skipped: chromium is not installed")
        sys.exit(77)
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    fractures = os.path.join(data, "berre2021", "csv", "case2.csv")
    mesh, page = os.path.join(scratch, "case2.msh"), os.path.join(scratch, "case2.html")
    run([dfnconvert, "-q", "mesh", "--box", "0,0,0,1,1,1", "--cells", "3,3,3", "--fractures", fractures,
         "--tol-dist", "0.1", "--tol-angle", "0.1", "-o", mesh])
    run([dfnconvert, "-q", "report", mesh, "--fractures", fractures, "--tol-dist", "0.1", "--tol-angle", "0.1",
         "-o", page])
    check_page(page)

    profile = os.path.join(scratch, "chromium_profile")
    blank = os.path.join(scratch, "blank.html")
    with open(blank, "w") as f:
        f.write("<!DOCTYPE html><html><body></body></html>\n")
    pixels, non_white, colours, saturated = measures(screenshot(chromium, blank, os.path.join(scratch, "blank.png"), profile))
    print("blank page: %d pixels, %d non-white, %d colours, %d saturated" % (pixels, non_white, colours, saturated))
    check(non_white == 0 and saturated == 0, "the measures see a blank page as blank")
    pixels, non_white, colours, saturated = measures(screenshot(chromium, page, os.path.join(scratch, "case2.png"), profile))
    print("report: %d pixels, %d non-white, %d colours, %d saturated" % (pixels, non_white, colours, saturated))
    check(non_white > 0.05 * pixels, "more than 5 % of the pixels are not white")
    check(saturated > 0.02 * pixels, "more than 2 % of the pixels are saturated colours (view, bars)")
    check(colours > 100, "more than 100 distinct colours")

    # The view alone, on a page of its size: mostly fracture colours, in many hues.
    view_page = os.path.join(scratch, "view.html")
    svg = [e for e in ET.parse(page).getroot().iter(SVG + "svg") if e.get("class") == "view"][0]
    ET.register_namespace("", SVG[1:-1])
    with open(view_page, "w") as f:
        f.write("<!DOCTYPE html><html><body style=\"margin:0\">" + ET.tostring(svg, encoding="unicode") +
                "</body></html>\n")
    png = screenshot(chromium, view_page, os.path.join(scratch, "view.png"), profile, "640,500")
    rgb = png[:, :, :3].astype(np.int32)
    saturated = rgb.max(axis=2) - rgb.min(axis=2) > 60
    share = np.count_nonzero(saturated) / saturated.size
    hues = hue_bins(rgb[saturated])
    print("view: %.1f %% saturated pixels, %d hue bins of 10 degrees with more than 300 pixels" % (100 * share, hues))
    check(share > 0.15, "more than 15 % of the view is fracture colour")
    check(hues >= 6, "the 9 fractures show in at least 6 hues")
    if failures:
        sys.exit("%d failures" % len(failures))


if __name__ == "__main__":
    main()
