#!/usr/bin/env python3
"""Writes the fuzzers' seed corpus, tests/fuzz/corpus/ (checked in; the build
and CI never run this). Run from the repository root after changing a source
asset:

    tests/fuzz/make_seeds.py [--import-tool build/samples/import/gregfold-import]

- gltf/: tests/data/curved_grid.gltf and samples/shoulder/sleeve.gltf
  minified, and two small hand-made assets that reach what those two do not
  (sparse accessors, byte strides, normalized and uint32 components, TEXCOORD_0,
  node matrices, TRS and children, inverse bind matrices, STEP, CUBICSPLINE and
  LINEAR animation channels, no indices).
- glb/: the same assets as GLB (buffer 0 in the BIN chunk), each behind the
  harness's flag byte (bit 0: the harness fixes the header's total length).
- network_json/: the two examples of docs/network-json.md, a file using what
  the reader must handle (edges before patches, a repeated key, unknown
  members, reversed edges), and, with --import-tool, curved_grid's network.
"""
import argparse
import base64
import json
import math
import pathlib
import struct
import subprocess
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "fuzz" / "corpus"


def minified(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


def data_uri(blob):
    return "data:application/octet-stream;base64," + base64.b64encode(blob).decode()


def features_asset():
    """One bent quad as 2 triangles; every feature the importer reads."""
    pos = [(0, 0, 0), (1, 0, 0), (1, 1, 0.2), (0, 1, 0.1)]
    # POSITION interleaved with NORMAL (byteStride 24), then uv, fold, joints, weights, indices, IBMs.
    inter = b"".join(struct.pack("<6f", *p, 0, 0, 1) for p in pos)
    uvs = b"".join(struct.pack("<2f", p[0], p[1]) for p in pos)
    fold = struct.pack("<4H", 0, 65535, 65535, 0)  # normalized unsigned short
    joints = struct.pack("<16B", *([0, 1, 0, 0] * 4))
    weights = b"".join(struct.pack("<4f", 0.75, 0.25, 0, 0) for _ in pos)
    indices = struct.pack("<6I", 0, 1, 2, 0, 2, 3)
    ibm = struct.pack("<16f", *[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]) * 2
    sparse_idx = struct.pack("<H", 2) + b"\0\0"
    sparse_val = struct.pack("<3f", 1, 1, 0.5)
    # An animation on "joint": STEP translation, CUBICSPLINE scale, LINEAR rotation as normalized shorts.
    times = struct.pack("<2f", 0, 1)
    steps = struct.pack("<6f", 0, 0, 0, 0.5, 0, 0)
    cubic = struct.pack("<18f", 0, 0, 0, 1, 1, 1, 0.5, 0, 0, 0, 0.5, 0, 2, 2, 2, 0, 0, 0)
    quats = struct.pack("<8h", 0, 0, 0, 32767, 0, 0, 23170, 23170)
    parts = [inter, uvs, fold, joints, weights, indices, ibm, sparse_idx, sparse_val, times, steps, cubic, quats]
    views, blob = [], b""
    for i, p in enumerate(parts):
        view = {"buffer": 0, "byteOffset": len(blob), "byteLength": len(p)}
        if i == 0:
            view["byteStride"] = 24
        views.append(view)
        blob += p
        while len(blob) % 4:
            blob += b"\0"
    c = math.cos(0.3)
    s = math.sin(0.3)
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "root", "matrix": [c, s, 0, 0, -s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "children": [1, 2]},
            {"name": "garment", "mesh": 0, "skin": 0, "translation": [0, 0, 1], "rotation": [0, 0, 0.0998, 0.995],
             "scale": [2, 2, 2]},
            {"name": "joint"},
        ],
        "skins": [{"joints": [0, 2], "inverseBindMatrices": 7}],
        "meshes": [{"name": "quad", "primitives": [{
            "mode": 4,
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "_FOLD": 3, "JOINTS_0": 4, "WEIGHTS_0": 5},
            "indices": 6}]}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": views,
        "accessors": [
            {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0.5],
             "sparse": {"count": 1, "indices": {"bufferView": 7, "componentType": 5123},
                        "values": {"bufferView": 8}}},
            {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "normalized": True, "count": 4, "type": "SCALAR"},
            {"bufferView": 3, "componentType": 5121, "count": 4, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC4"},
            {"bufferView": 5, "componentType": 5125, "count": 6, "type": "SCALAR"},
            {"bufferView": 6, "componentType": 5126, "count": 2, "type": "MAT4"},
            {"bufferView": 9, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
            {"bufferView": 10, "componentType": 5126, "count": 2, "type": "VEC3"},
            {"bufferView": 11, "componentType": 5126, "count": 6, "type": "VEC3"},
            {"bufferView": 12, "componentType": 5122, "normalized": True, "count": 2, "type": "VEC4"},
        ],
        "animations": [{"name": "wave", "channels": [
            {"sampler": 0, "target": {"node": 2, "path": "translation"}},
            {"sampler": 1, "target": {"node": 2, "path": "scale"}},
            {"sampler": 2, "target": {"node": 2, "path": "rotation"}}],
            "samplers": [{"input": 8, "output": 9, "interpolation": "STEP"},
                         {"input": 8, "output": 10, "interpolation": "CUBICSPLINE"},
                         {"input": 8, "output": 11}]}],
    }
    return doc, blob


def unindexed_asset():
    """Two triangles without indices, one as a zero-filled accessor plus sparse values."""
    tris = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    blob = b"".join(struct.pack("<3f", *p) for p in tris)
    doc = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": [{"buffer": 0, "byteLength": len(blob)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
    }
    return doc, blob


def embedded(doc, blob):
    d = json.loads(json.dumps(doc))
    d["buffers"][0]["uri"] = data_uri(blob)
    return d


def split_embedded(path):
    doc = json.loads(path.read_text())
    uri = doc["buffers"][0]["uri"]
    blob = base64.b64decode(uri.split(",", 1)[1])
    del doc["buffers"][0]["uri"]
    return doc, blob


def glb(doc, blob):
    js = minified(doc)
    js += b" " * (-len(js) % 4)
    blob += b"\0" * (-len(blob) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    out = struct.pack("<III", 0x46546C67, 2, total)
    out += struct.pack("<II", len(js), 0x4E4F534A) + js
    out += struct.pack("<II", len(blob), 0x004E4942) + blob
    return out


def patch_text(x0):
    grid = [[x0 + i, j, 0.25 * ((i * 7 + j * 3) % 3)] for j in range(4) for i in range(4)]
    twins = [grid[5], grid[6], grid[9], grid[10]]
    return json.dumps(grid + twins, separators=(",", ":"))


def network_seeds(import_tool):
    docs = ROOT / "docs" / "network-json.md"
    blocks = docs.read_text().split("```json\n")[1:]
    seeds = {f"docs_example_{i}.json": b.split("```")[0].encode() for i, b in enumerate(blocks)}
    seeds["reader_corners.json"] = (
        '{"edges":[{"b":1,"ea":"u1","a":0,"eb":"u0","reversed":true,"note":[{"x":null}]}],'
        '"drive":{"deep":[[[1.5e3,-2,"s"]]]},"patches":[],'
        f'"patches":[{patch_text(0)},{patch_text(3)},{patch_text(6)}],'
        '"edges":[{"a":0,"ea":"u1","b":1,"eb":"u0"},{"a":1,"ea":"u1","b":2,"eb":"u0","reversed":false},'
        '{"a":2,"ea":"v1","b":2,"eb":"v0","a":2}]}'
    ).encode()
    if import_tool:
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp) / "curved_grid.json"
            subprocess.run([import_tool, str(ROOT / "tests/data/curved_grid.gltf"), "--out", str(out)], check=True,
                           stdout=subprocess.DEVNULL)
            seeds["curved_grid.json"] = out.read_bytes()
    return seeds


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--import-tool", help="gregfold-import, to add curved_grid's network to network_json/")
    args = ap.parse_args()
    assets = {
        "curved_grid": split_embedded(ROOT / "tests/data/curved_grid.gltf"),
        "sleeve": split_embedded(ROOT / "samples/shoulder/sleeve.gltf"),
        "features": features_asset(),
        "unindexed": unindexed_asset(),
    }
    for sub in ("gltf", "glb", "network_json"):
        (OUT / sub).mkdir(parents=True, exist_ok=True)
    for name, (doc, blob) in assets.items():
        (OUT / "gltf" / f"{name}.gltf").write_bytes(minified(embedded(doc, blob)))
        (OUT / "glb" / f"{name}.glb").write_bytes(b"\x01" + glb(doc, blob))
    for name, text in network_seeds(args.import_tool).items():
        (OUT / "network_json" / name).write_bytes(text)


if __name__ == "__main__":
    main()
