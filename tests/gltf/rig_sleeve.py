#!/usr/bin/env python3
"""Gives samples/shoulder/sleeve.gltf its inverse bind matrices and a
raise-arm clip (docs/gltf.md#the-sample-sleeves-rig).

The sleeve's skin has two joints, torso (node 1, at the origin) and
upper_arm (node 2, its child, translated to the shoulder joint). Without
inverseBindMatrices glTF skinning uses identity, which moves every vertex by
upper_arm's translation (6.73 units). The inverse bind matrix of each joint
is the inverse of its world transform at rest, so the rest pose skins every
vertex to itself. The clip 'raise_arm' turns upper_arm about +z (the
shoulder sample's raise axis) from 0 to 90 to 180 degrees over 2 seconds,
LINEAR (slerp).

Run once from the repository root: python3 tests/gltf/rig_sleeve.py
(it refuses a file that already has inverse bind matrices).
"""
import base64
import json
import math
import struct
import sys
from pathlib import Path

PATH = Path(__file__).resolve().parents[2] / "samples/shoulder/sleeve.gltf"
PREFIX = "data:application/octet-stream;base64,"


def world_translation(nodes, index, parents):
    """The node's world translation; the sleeve's joints have no rotation or scale."""
    t = [0.0, 0.0, 0.0]
    while index is not None:
        node = nodes[index]
        assert "rotation" not in node and "scale" not in node and "matrix" not in node, node
        for k, v in enumerate(node.get("translation", [0, 0, 0])):
            t[k] += v
        index = parents.get(index)
    return t


def main():
    g = json.loads(PATH.read_text())
    skin = g["skins"][0]
    if "inverseBindMatrices" in skin:
        sys.exit(f"{PATH}: already has inverse bind matrices")
    buf = g["buffers"][0]
    data = bytearray(base64.b64decode(buf["uri"][len(PREFIX):]))
    assert len(data) == buf["byteLength"]
    parents = {c: p for p, n in enumerate(g["nodes"]) for c in n.get("children", [])}

    def add_view(payload):
        while len(data) % 4:
            data.append(0)
        g["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(payload)})
        data.extend(payload)
        return len(g["bufferViews"]) - 1

    def add_accessor(view, count, type_, **extra):
        g["accessors"].append({"bufferView": view, "componentType": 5126, "count": count, "type": type_, **extra})
        return len(g["accessors"]) - 1

    ibm = b""
    for joint in skin["joints"]:
        t = world_translation(g["nodes"], joint, parents)
        # Column-major inverse of a translation.
        ibm += struct.pack("<16f", 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -t[0], -t[1], -t[2], 1)
    skin["inverseBindMatrices"] = add_accessor(add_view(ibm), len(skin["joints"]), "MAT4")

    times = [0.0, 1.0, 2.0]
    degrees = [0.0, 90.0, 180.0]
    rotations = b"".join(struct.pack("<4f", 0, 0, math.sin(math.radians(d) / 2), math.cos(math.radians(d) / 2)) for d in degrees)
    t_acc = add_accessor(add_view(struct.pack(f"<{len(times)}f", *times)), len(times), "SCALAR", min=[times[0]], max=[times[-1]])
    r_acc = add_accessor(add_view(rotations), len(degrees), "VEC4")
    arm = next(i for i, n in enumerate(g["nodes"]) if n.get("name") == "upper_arm")
    g["animations"] = [{
        "name": "raise_arm",
        "channels": [{"sampler": 0, "target": {"node": arm, "path": "rotation"}}],
        "samplers": [{"input": t_acc, "output": r_acc, "interpolation": "LINEAR"}],
    }]
    g["asset"]["generator"] += "; inverse bind matrices and the raise_arm clip by tests/gltf/rig_sleeve.py"
    buf["byteLength"] = len(data)
    buf["uri"] = PREFIX + base64.b64encode(bytes(data)).decode()
    PATH.write_text(json.dumps(g, indent=1) + "\n")


if __name__ == "__main__":
    main()
