#!/usr/bin/env python3
"""Writes docs/images/imported_garments.png: each glTF fixture of tests/data/
(docs/gltf.md#fixtures) worn by the shoulder sample, a row a fixture at 0, 90
and 180 degrees of the arm's raise (each row is `shoulder --garment FILE
--strip ROW.png`; this script runs the sample and stacks the rows). Under
each painted sleeve's row (the fold is a few pixels at the figure's
framing) and the folded grid's, a row of its shoulder close up at 90, 135 and 180 degrees: three
tiles of the same run's closeup_sheet.png, under the labels of its strip
(the 135 degree tile's band left blank).

  python3 samples/shoulder/imported_garments.py build/samples/shoulder/shoulder
  python3 samples/shoulder/imported_garments.py SHOULDER --out FILE.png --size 320x200

Standard library only: the rows are decoded (8-bit RGBA, any PNG filter) and
the sheet is written as 8-bit RGB, zlib level 9, each row's filter the one
that compresses it best. The sample needs a Vulkan device (lavapipe will do:
VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json).
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# fold_sleeve.gltf (its wrist closed by a triangle fan) stays in the tests
# (tests/check_shoulder_fixtures.cmake); the picture shows the garment with
# triangles a modeller makes, fold_sleeve_taper.gltf (docs/gltf.md#fixtures).
FIXTURES = ["tube", "skinned_sleeve", "folded_grid", "uv_sphere", "fold_sleeve_taper", "fold_sleeve_quads"]
# A close-up row under theirs: the painted sleeves' (the fold is a few
# pixels at the figure's framing) and the folded grid's (its ripples, about
# 5 pixels apart there, are drawn without their shadow; close up they are
# large enough to shade, shaders/README.md).
CLOSE_UPS = {"fold_sleeve_taper", "fold_sleeve_quads", "folded_grid"}
PAD = 6  # the sample's contact sheets' border (contact_sheet in samples/shoulder/main.cpp)


def read_png(path):
    """(width, height, rows of RGBA bytes) of an 8-bit RGBA, non-interlaced PNG."""
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if (depth, colour, interlace) != (8, 6, 0):
                sys.exit(f"{path}: not 8-bit RGBA non-interlaced (depth {depth}, colour type {colour})")
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), width * 4, [], bytearray(width * 4)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 4] if i >= 4 else 0
            b, c = prev[i], prev[i - 4] if i >= 4 else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, rows


def filtered(line, prev, f):
    """`line` (RGB) under PNG filter f (0 none, 1 sub, 2 up) against `prev`."""
    if f == 0:
        return bytes([0]) + line
    out = bytearray([f])
    for i, v in enumerate(line):
        out.append((v - (line[i - 3] if i >= 3 else 0)) & 255 if f == 1 else (v - prev[i]) & 255)
    return bytes(out)


def write_png(path, width, rows):
    """Rows of RGBA bytes as an RGB PNG."""
    rgb = [bytes(b for i, b in enumerate(r) if i % 4 != 3) for r in rows]
    raw, prev = bytearray(), bytes(width * 3)
    for line in rgb:
        raw += min((filtered(line, prev, f) for f in (0, 1, 2)), key=lambda x: len(zlib.compress(x, 9)))
        prev = line

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, len(rows), 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_bytes(png)


def closeup_row(strip_width, strip_rows, closeup):
    """A strip-like row (same width and layout) of the close-up sheet's
    90, 135 and 180 degree tiles (its tiles 1, 2 and 3 of 2 x 2), each under
    the band of the strip's tile of that raise (90: tile 1, 180: tile 2;
    135 blank)."""
    cw, ch, rows = closeup
    tw, th = (cw - 3 * PAD) // 2, (ch - 3 * PAD) // 2
    tile_h = len(strip_rows) - 2 * PAD
    band = tile_h - th
    if band < 0 or strip_width != 3 * (tw + PAD) + PAD:
        sys.exit(f"close-up tiles {tw} x {th} do not fit the strip's {strip_width} x {len(strip_rows)}")
    blank = bytes(strip_rows[PAD + band // 2][PAD * 4:(PAD + 1) * 4]) * tw  # the band's background
    out = [bytes(strip_rows[0])] * PAD
    for y in range(tile_h):
        line = bytearray(strip_rows[0][:PAD * 4])
        for column, (tile, band_of) in enumerate(((1, 1), (2, None), (3, 2))):
            x0 = PAD + column * (tw + PAD)
            if y < band:
                line += blank if band_of is None else strip_rows[PAD + y][(PAD + band_of * (tw + PAD)) * 4:(PAD + band_of * (tw + PAD) + tw) * 4]
            else:
                cx, cy = PAD + (tile % 2) * (tw + PAD), PAD + (tile // 2) * (th + PAD) + y - band
                line += rows[cy][cx * 4:(cx + tw) * 4]
            line += strip_rows[0][:PAD * 4]
        out.append(bytes(line))
    return out + [bytes(strip_rows[0])] * PAD


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("shoulder", help="the shoulder sample's executable")
    ap.add_argument("--out", default=str(ROOT / "docs" / "images" / "imported_garments.png"))
    ap.add_argument("--size", default="320x200", help="one tile, WxH")
    args = ap.parse_args()
    rows, width = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for name in FIXTURES:
            strip = Path(tmp) / f"{name}.png"
            cmd = [args.shoulder, "--frames", "2", "--size", args.size, "--garment", str(ROOT / "tests" / "data" / f"{name}.gltf"),
                   "--strip", str(strip), "--out", str(Path(tmp) / name)]
            run = subprocess.run(cmd, capture_output=True, text=True, env=os.environ)
            if run.returncode != 0:
                sys.exit(f"{' '.join(cmd)} exited {run.returncode}:\n{run.stdout}\n{run.stderr}")
            w, _, strip_rows = read_png(strip)
            if width and w != width:
                sys.exit(f"{strip}: {w} pixels wide, the others {width}")
            width = w
            rows += strip_rows[:-PAD]  # one border between rows, not two
            if name in CLOSE_UPS:
                rows += closeup_row(w, strip_rows, read_png(Path(tmp) / name / "closeup_sheet.png"))[:-PAD]
            print(f"{name}: {len(strip_rows)} rows", flush=True)
    rows += rows[:PAD]  # the last row's lower border
    write_png(args.out, width, rows)
    print(f"wrote {args.out}: {width} x {len(rows)}, {Path(args.out).stat().st_size} bytes")


if __name__ == "__main__":
    main()
