"""Checks that a PNG written by tools/paraview_metric.py is a picture, not a blank frame.

    python3 tests/paraview/check_png.py OUT.png [--min-size W H]

Plain Python (zlib, struct): runs under /usr/bin/python3 or pvpython alike, since on
Debian 12 python3-vtk9 is gone while ParaView is installed. Decodes 8-bit RGB/RGBA,
non-interlaced PNGs (what ParaView writes) and requires
  - at least the given size (default 1400 x 900, the script's default),
  - >= 2% of the pixels differing from the background (the most common colour),
  - >= 64 distinct colours (shaded, colour-mapped glyphs, not a flat fill),
  - >= 0.2% of the pixels saturated (max - min channel >= 80: the h3 colour map; the
    context drawn in grey and black alone would not pass).
Prints the figures; exit code 0 when all hold, 1 otherwise.
"""
import argparse
import struct
import sys
import zlib
from collections import Counter


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG (bad signature)")
    pos = 8
    idat = []
    header = None
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace != 0:
        raise ValueError(f"unsupported PNG: bit depth {depth}, colour type {colour}, "
                         f"interlace {interlace}")
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = width * bpp
    if len(raw) != height * (stride + 1):
        raise ValueError(f"image data is {len(raw)} bytes, expected {height * (stride + 1)}")
    rows = []
    prev = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        ftype = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        if ftype == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 0xFF
        elif ftype == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 0xFF
        elif ftype == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 0xFF
        elif ftype == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 0xFF
        elif ftype != 0:
            raise ValueError(f"row {y}: unknown filter type {ftype}")
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("png")
    ap.add_argument("--min-size", type=int, nargs=2, default=[1400, 900])
    args = ap.parse_args()
    try:
        width, height, bpp, rows = read_png(args.png)
    except (OSError, ValueError, zlib.error) as e:
        print(f"{args.png}: {e}")
        return 1
    counts = Counter()
    saturated = 0
    for line in rows:
        for i in range(0, len(line), bpp):
            r, g, b = line[i], line[i + 1], line[i + 2]
            counts[(r, g, b)] += 1
            if max(r, g, b) - min(r, g, b) >= 80:
                saturated += 1
    total = width * height
    background, bg_count = counts.most_common(1)[0]
    drawn = (total - bg_count) / total
    print(f"{args.png}: {width}x{height}, background {background}, "
          f"{100 * drawn:.1f}% drawn, {len(counts)} colours, "
          f"{100 * saturated / total:.2f}% saturated")
    problems = []
    if width < args.min_size[0] or height < args.min_size[1]:
        problems.append(f"smaller than {args.min_size[0]}x{args.min_size[1]}")
    if drawn < 0.02:
        problems.append("blank: under 2% of the pixels differ from the background")
    if len(counts) < 64:
        problems.append("under 64 distinct colours")
    if saturated < 0.002 * total:
        problems.append("no colour-mapped glyphs: under 0.2% saturated pixels")
    for p in problems:
        print(f"{args.png}: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
