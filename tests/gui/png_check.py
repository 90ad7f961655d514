#!/usr/bin/env python3
"""Check a screenshot PNG without third-party modules (zlib only).

usage: png_check.py FILE.png WIDTH HEIGHT [--skeleton-in X0 X1 ...]

Decodes 8-bit RGB/RGBA PNGs (all five row filters), checks the size, that the picture is
not blank (many distinct colours, real contrast) and, for each --skeleton-in column band
given as fractions of the width, that both limb tints are drawn there: warm orange
(left limbs) and cool blue (right limbs).
"""
import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype not in (2, 6):
                raise SystemExit(f"{path}: unsupported PNG (depth {depth}, colour type {ctype})")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def main():
    path, want_w, want_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    bands = []
    args = sys.argv[4:]
    if args and args[0] == "--skeleton-in":
        vals = [float(v) for v in args[1:]]
        bands = list(zip(vals[0::2], vals[1::2]))
    w, h, bpp, rows = decode(path)
    if (w, h) != (want_w, want_h):
        raise SystemExit(f"{path}: size {w}x{h}, expected {want_w}x{want_h}")
    colours, lum_sum, lum_sq, n = set(), 0.0, 0.0, 0
    for y in range(0, h, 2):
        r = rows[y]
        for x in range(0, w, 2):
            px = r[x * bpp:x * bpp + 3]
            colours.add(px)
            l = 0.3 * px[0] + 0.59 * px[1] + 0.11 * px[2]
            lum_sum += l
            lum_sq += l * l
            n += 1
    mean = lum_sum / n
    std = (lum_sq / n - mean * mean) ** 0.5
    print(f"{path}: {w}x{h}, {len(colours)} colours, luminance mean {mean:.1f} std {std:.1f}")
    if len(colours) < 200 or std < 8.0:
        raise SystemExit(f"{path}: looks blank ({len(colours)} colours, std {std:.1f})")
    for x0f, x1f in bands:
        x0, x1 = int(x0f * w), int(x1f * w)
        warm = cool = 0
        for y in range(h):
            r = rows[y]
            for x in range(x0, x1):
                R, G, B = r[x * bpp], r[x * bpp + 1], r[x * bpp + 2]
                if R > 150 and R - B > 80 and R > G + 25:
                    warm += 1
                elif B > 150 and B - R > 70 and B > G + 10:
                    cool += 1
        print(f"  band {x0f:.2f}-{x1f:.2f}: {warm} warm (left limb) px, {cool} cool (right limb) px")
        if warm < 150 or cool < 150:
            raise SystemExit(f"{path}: no skeleton drawn in band {x0f:.2f}-{x1f:.2f}")


if __name__ == "__main__":
    main()
