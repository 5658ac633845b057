#!/usr/bin/env python3
"""Writes cloth.gltf: a banner of 12 x 9 quads (as triangles), 2 m wide and
1.5 m high in x-y, hanging nearly flat with two shallow vertical folds in z
(0.05 m), with TEXCOORD_0 running 0..1 across it, for the host_engine
sample's textured garment. Quads this small keep each patch nearly planar,
so the patch build does not round the banner's corners or bow its edges (6 x
4 quads with a 0.18 m wave read as a cushion). Run from this folder."""
import base64, json, math, struct

COLS, ROWS, W, H = 12, 9, 2.0, 1.5
pos, uv, idx = [], [], []
for j in range(ROWS + 1):
    for i in range(COLS + 1):
        x, y = W * i / COLS - W / 2, H * j / ROWS
        pos.append((x, y, 0.05 * math.sin(2.0 * math.pi * x) * (1.0 - 0.5 * y / H)))
        uv.append((i / COLS, 1.0 - j / ROWS))
for j in range(ROWS):
    for i in range(COLS):
        a = j * (COLS + 1) + i
        b, c, d = a + 1, a + COLS + 1, a + COLS + 2
        idx += [a, b, d, a, d, c]
blob = b"".join(struct.pack("<3f", *p) for p in pos) + b"".join(struct.pack("<2f", *t) for t in uv) \
    + b"".join(struct.pack("<H", k) for k in idx)
np, nt = 12 * len(pos), 8 * len(uv)
gltf = {
    "asset": {"version": "2.0", "generator": "samples/host_engine/make_cloth.py"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "banner", "mesh": 0}],
    "meshes": [{"name": "banner", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
    "buffers": [{"uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode(), "byteLength": len(blob)}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": np},
                    {"buffer": 0, "byteOffset": np, "byteLength": nt},
                    {"buffer": 0, "byteOffset": np + nt, "byteLength": 2 * len(idx)}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": [min(p[k] for p in pos) for k in range(3)], "max": [max(p[k] for p in pos) for k in range(3)]},
        {"bufferView": 1, "componentType": 5126, "count": len(uv), "type": "VEC2"},
        {"bufferView": 2, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
}
with open("cloth.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
    f.write("\n")
