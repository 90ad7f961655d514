#!/usr/bin/env python3
"""Check a screenshot PNG without third-party modules (zlib only).

usage: png_check.py FILE.png WIDTH HEIGHT [--skeleton-in X0 X1 ...] [--centred-in X0 X1 ...]
                    [--empty-in X0 X1] [--ghost-in X0 X1] [--marker-in X0 X1] [--map-in X0 X1 Y0 Y1]

Decodes 8-bit RGB/RGBA PNGs (all five row filters), checks the size, that the picture is
not blank (many distinct colours, real contrast) and, for each --skeleton-in column band
given as fractions of the width (rows 12%-85% of the height, where the 3D views are), that both limb tints are drawn there: warm orange
(left limbs) and cool blue (right limbs). --centred-in: as --skeleton-in, and the limb pixels' mean column lies in the band's middle
half (a viewport whose camera follows the character keeps it in view, not cut off at an
edge). --empty-in is the control: a band that must have
next to none of either (the world axes are also red and blue, but not these hues).
--ghost-in: the Compare view's translucent mint skeleton is drawn in the band (green above
red and blue, which no limb, bone, floor or axis has); --marker-in: foot-contact markers
(yellow and lime: green as high as red, unlike the orange limbs' highlights) in the band's lower part (rows 30%-85%, below the overlay text).
--map-in is the style map's rectangle (fractions of width and height): it must show points
of at least three label colours (saturated pixels in three of twelve hue sectors, each
sector at least 12 pixels: three dots of radius 4 or more).
"""
import colorsys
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
    bands, centred, empty, ghost, marker, map_rect = [], [], [], [], [], []
    args, target = sys.argv[4:], None
    for a in args:
        if a == "--skeleton-in":
            target = bands
        elif a == "--centred-in":
            target = centred
        elif a == "--empty-in":
            target = empty
        elif a == "--ghost-in":
            target = ghost
        elif a == "--marker-in":
            target = marker
        elif a == "--map-in":
            target = map_rect
        else:
            target.append(float(a))
    bands = list(zip(bands[0::2], bands[1::2]))
    centred = list(zip(centred[0::2], centred[1::2]))
    empty = list(zip(empty[0::2], empty[1::2]))
    ghost = list(zip(ghost[0::2], ghost[1::2]))
    marker = list(zip(marker[0::2], marker[1::2]))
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
    def count(x0f, x1f):
        """(warm px, cool px, mean column of both as a fraction of the width or None)."""
        x0, x1 = int(x0f * w), int(x1f * w)
        warm = cool = 0
        column_sum = 0
        # Rows of the 3D views only: not the menu/toolbars (accent-blue checkboxes) above,
        # nor the timeline (accent-blue slider) below.
        for y in range(int(0.12 * h), int(0.85 * h)):
            r = rows[y]
            for x in range(x0, x1):
                R, G, B = r[x * bpp], r[x * bpp + 1], r[x * bpp + 2]
                # Orange limbs: R > G > B with a clear gap each way (the red X axis has G == B).
                if R > 140 and R - G > 30 and G - B > 40:
                    warm += 1
                    column_sum += x
                # Blue limbs: B > G > R, green well above red (the Z axis is a duller blue).
                elif B > 150 and B - G > 25 and G - R > 0.25 * B:
                    cool += 1
                    column_sum += x
        return warm, cool, column_sum / (warm + cool) / w if warm + cool else None

    for x0f, x1f, must_centre in [(a, b, False) for a, b in bands] + [(a, b, True) for a, b in centred]:
        warm, cool, mean_x = count(x0f, x1f)
        where = f", mean column {mean_x:.3f}" if mean_x is not None else ""
        print(f"  band {x0f:.2f}-{x1f:.2f}: {warm} warm (left limb) px, {cool} cool (right limb) px{where}")
        if warm < 150 or cool < 150:
            raise SystemExit(f"{path}: no skeleton drawn in band {x0f:.2f}-{x1f:.2f}")
        quarter = 0.25 * (x1f - x0f)
        if must_centre and not (x0f + quarter <= mean_x <= x1f - quarter):
            raise SystemExit(f"{path}: the skeleton in band {x0f:.2f}-{x1f:.2f} is off centre (mean column {mean_x:.3f})")
    for x0f, x1f in empty:
        warm, cool, _ = count(x0f, x1f)
        print(f"  control band {x0f:.2f}-{x1f:.2f}: {warm} warm px, {cool} cool px")
        if warm > 30 or cool > 30:
            raise SystemExit(f"{path}: limb colours found in band {x0f:.2f}-{x1f:.2f}, which should be empty")

    def count_where(x0f, x1f, y0f, y1f, test):
        x0, x1 = int(x0f * w), int(x1f * w)
        found = 0
        for y in range(int(y0f * h), int(y1f * h)):
            r = rows[y]
            for x in range(x0, x1):
                if test(r[x * bpp], r[x * bpp + 1], r[x * bpp + 2]):
                    found += 1
        return found

    for x0f, x1f in ghost:
        n = count_where(x0f, x1f, 0.12, 0.85, lambda R, G, B: G > 70 and G - R > 18 and G - B > 6)
        print(f"  ghost band {x0f:.2f}-{x1f:.2f}: {n} mint px")
        if n < 150:
            raise SystemExit(f"{path}: no ghosted skeleton in band {x0f:.2f}-{x1f:.2f}")
    for x0f, x1f in marker:
        n = count_where(x0f, x1f, 0.30, 0.85, lambda R, G, B: G > 160 and G > R - 20 and B < 0.5 * G)
        print(f"  marker band {x0f:.2f}-{x1f:.2f}: {n} yellow px")
        if n < 40:
            raise SystemExit(f"{path}: no foot-contact marker in band {x0f:.2f}-{x1f:.2f}")
    if map_rect:
        x0, x1, y0, y1 = int(map_rect[0] * w), int(map_rect[1] * w), int(map_rect[2] * h), int(map_rect[3] * h)
        sectors = [0] * 12
        for y in range(y0, y1):
            r = rows[y]
            for x in range(x0, x1):
                R, G, B = r[x * bpp], r[x * bpp + 1], r[x * bpp + 2]
                if max(R, G, B) > 120 and max(R, G, B) - min(R, G, B) > 70:
                    hue = colorsys.rgb_to_hsv(R / 255, G / 255, B / 255)[0]
                    sectors[int(hue * 12) % 12] += 1
        filled = sum(1 for c in sectors if c >= 12)
        print(f"  map {map_rect}: saturated px per hue sector {sectors}, {filled} sectors with points")
        if filled < 3:
            raise SystemExit(f"{path}: the style map shows fewer than three label colours")


if __name__ == "__main__":
    main()
