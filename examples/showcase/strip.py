#!/usr/bin/env python3
"""Puts PNG frames side by side into one PNG (the showcase's sequence strip, README "Showcase").

    strip.py [--crop X,Y,W,H] OUT.png FRAME.png [FRAME.png ...]

--crop keeps that rectangle of every frame (pixels, from the top left).

Reads the 8-bit RGB or RGBA, non-interlaced PNGs wetcloth writes (alpha dropped); every frame
must have the same height. Python's standard library only (zlib for the DEFLATE streams; PNG
filters per the PNG specification, section 9).
"""

import struct
import sys
import zlib


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    if header is None:
        raise ValueError(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace != 0:
        raise ValueError(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs are read")
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                line[i] = (line[i] + paeth(a, b, c)) & 255
            elif kind != 0:
                raise ValueError(f"{path}: unknown PNG filter {kind}")
        prev = line
        rgb = line if bpp == 3 else bytearray(v for i, v in enumerate(line) if i % 4 != 3)
        rows.append(bytes(rgb))
    return width, height, rows


def write_png(path, width, height, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    raw = b"".join(b"\0" + row for row in rows)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def crop(frame, rect, path):
    width, height, rows = frame
    x, y, w, h = rect
    if x < 0 or y < 0 or w < 1 or h < 1 or x + w > width or y + h > height:
        raise ValueError(f"{path}: --crop {x},{y},{w},{h} is outside the {width}x{height} frame")
    return w, h, [row[3 * x:3 * (x + w)] for row in rows[y:y + h]]


def main(argv):
    rect = None
    if argv[:1] == ["--crop"] and len(argv) > 1:
        try:
            rect = [int(v) for v in argv[1].split(",")]
        except ValueError:
            rect = []
        if len(rect) != 4:
            print(f"strip.py: --crop {argv[1]}: expected X,Y,W,H", file=sys.stderr)
            return 2
        argv = argv[2:]
    if len(argv) < 2:
        print("usage: strip.py [--crop X,Y,W,H] OUT.png FRAME.png [FRAME.png ...]", file=sys.stderr)
        return 2
    out, frames = argv[0], [read_png(p) for p in argv[1:]]
    if rect:
        frames = [crop(f, rect, p) for f, p in zip(frames, argv[1:])]
    height = frames[0][1]
    if any(h != height for _, h, _ in frames):
        print(f"strip.py: {out}: the frames differ in height", file=sys.stderr)
        return 1
    gap = 4  # a dark gap between frames
    width = sum(w for w, _, _ in frames) + gap * (len(frames) - 1)
    rows = []
    for y in range(height):
        row = b""
        for k, (w, _, r) in enumerate(frames):
            if k:
                row += b"\x10" * (3 * gap)
            row += r[y]
        rows.append(row)
    write_png(out, width, height, rows)
    print(f"wrote {out}: {len(frames)} frames, {width}x{height}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (OSError, ValueError, zlib.error) as e:
        print(f"strip.py: {e}", file=sys.stderr)
        sys.exit(1)
