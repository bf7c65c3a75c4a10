#!/usr/bin/env python3
"""png_stats.py A.png [B.png] X0 Y0 X1 Y1: what a screenshot shows in the box [X0, X1) x [Y0, Y1)
(pixels), read with Python's own zlib (no image library): prints "colours N" (distinct RGB
values in A's box), "foreground F" (the fraction of the box's pixels that are not the page's
white background) and, with B, "changed F" (the fraction of the box's pixels whose RGB differs
between A and B by more than 8 in any channel). For the 3-D viewer's test (tests/test_viewer.c).
"""
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise SystemExit(f"{path}: only 8-bit RGB/RGBA, not interlaced (depth {depth}, type {ctype})")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev, at = [], bytearray(stride), 0
    for _ in range(h):
        ftype, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def pixels(img, box):
    w, h, bpp, rows = img
    x0, y0, x1, y1 = box
    for y in range(max(0, y0), min(h, y1)):
        r = rows[y]
        for x in range(max(0, x0), min(w, x1)):
            yield r[bpp * x:bpp * x + 3]


def main(argv):
    if len(argv) not in (6, 7):
        raise SystemExit(__doc__)
    box = tuple(int(v) for v in argv[-4:])
    a = read_png(argv[1])
    pa = list(pixels(a, box))
    print(f"colours {len(set(pa))}")
    white = bytes((255, 255, 255))
    fg = sum(1 for p in pa if p != white) / max(1, len(pa))
    print(f"foreground {fg:.6f}")
    if len(argv) == 7:
        pb = list(pixels(read_png(argv[2]), box))
        changed = sum(1 for p, q in zip(pa, pb) if max(abs(p[i] - q[i]) for i in range(3)) > 8)
        print(f"changed {changed / max(1, len(pa)):.6f}")


if __name__ == "__main__":
    main(sys.argv)
