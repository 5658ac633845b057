#!/usr/bin/env python3
"""Writes the glTF fixtures of issue 11 into tests/data/ (docs/gltf.md#fixtures).

  tube.gltf            a triangulated quad tube, sleeve-sized (radius 6 cm,
                       30 cm long, 24 x 10 quads), smooth normals, the UV seam's
                       vertices repeated as an exporter writes them
  skinned_sleeve.gltf  a sleeve from the shoulder to the wrist (55 cm, 16 x 20
                       quads) on a three-bone rig (shoulder, upper_arm,
                       forearm, under an Armature node), weights blended
                       smoothly over the elbow, inverse bind matrices, and a
                       clip 'raise_arm' (upper_arm raised 0-60-120 degrees
                       about +z, the elbow bent 0-5-10 degrees, LINEAR)
  folded_grid.gltf     a cloth-like 40 x 40 quad grid (1.2 m, 3 cm cells) with
                       tight folds 3.5 cm deep whose ridges wander, so the
                       quads are twisted (105 of 1,600 have their two
                       triangles' planes over 40 degrees apart, at most 64),
                       triangulated with mixed diagonals, vertices shared
  uv_sphere.gltf       a UV sphere (radius 10 cm, 16 segments, 12 rings) whose
                       poles are triangle fans, one pole vertex a triangle
  fold_sleeve.gltf     the skinned sleeve with its wrist closed by a triangle
                       fan, _FOLD painted on the fourth ring from the top, and
                       the fold driver in the mesh's extras (gregfold_fold,
                       docs/gltf.md#extras)
  fold_sleeve_quads.gltf  the same without the fan, all quads, its max_fold
                       8 cm instead of 1.6 cm, _FOLD tapering round its
                       ring as fold_sleeve_taper's (1 on top to 0.4
                       underneath; painted 1 all round, its lip and shadow
                       were an even band, read as an armband)
  fold_sleeve_taper.gltf  the rigged sleeve narrowing from 16 columns to 12
                       in a transition ring of quads and 4 triangles, its
                       cuff open, _FOLD tapering round the fourth ring from 1
                       on top to 0.4 underneath, the same driver

All carry TEXCOORD_0 and NORMAL; buffers are embedded (base64), so each
fixture is one file. The output is deterministic: float32 values packed
little-endian, JSON written with sorted keys.

  python3 tests/gltf/make_fixtures.py            writes tests/data/*.gltf
  python3 tests/gltf/make_fixtures.py --out DIR  writes them into DIR
  python3 tests/gltf/make_fixtures.py --check    regenerates into a temporary
                                                 folder and compares (exit 1
                                                 naming any file that differs)
"""
import argparse
import base64
import json
import math
import struct
import sys
import tempfile
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data"
GENERATOR = "tests/gltf/make_fixtures.py"
FLOAT, UBYTE, USHORT = 5126, 5121, 5123


def f32(x):
    """x rounded to float32, as a Python float (what the file holds)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


class Gltf:
    """One glTF document with a single embedded buffer."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": GENERATOR}, "bufferViews": [], "accessors": []}
        self.data = bytearray()

    def view(self, payload):
        while len(self.data) % 4:
            self.data.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)})
        self.data.extend(payload)
        return len(self.doc["bufferViews"]) - 1

    def floats(self, rows, type_, bounds=False):
        """A float accessor, one row (a list of components) an element."""
        flat = [f32(c) for row in rows for c in row]
        acc = {"bufferView": self.view(struct.pack(f"<{len(flat)}f", *flat)), "componentType": FLOAT, "count": len(rows), "type": type_}
        if bounds:
            k = len(rows[0])
            acc["min"] = [min(flat[i::k]) for i in range(k)]
            acc["max"] = [max(flat[i::k]) for i in range(k)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def ints(self, values, type_, component):
        fmt = "B" if component == UBYTE else "H"
        payload = struct.pack(f"<{len(values)}{fmt}", *values)
        self.doc["accessors"].append({"bufferView": self.view(payload), "componentType": component, "count": len(values) // (4 if type_ == "VEC4" else 1),
                                      "type": type_})
        return len(self.doc["accessors"]) - 1

    def mesh(self, name, positions, normals, uvs, triangles, extra_attributes=None, extras=None):
        attributes = {"POSITION": self.floats(positions, "VEC3", bounds=True), "NORMAL": self.floats(normals, "VEC3"),
                      "TEXCOORD_0": self.floats(uvs, "VEC2")}
        attributes.update(extra_attributes or {})
        indices = self.ints([i for t in triangles for i in t], "SCALAR", USHORT)
        mesh = {"name": name, "primitives": [{"attributes": attributes, "indices": indices, "mode": 4}]}
        if extras:
            mesh["extras"] = extras
        self.doc.setdefault("meshes", []).append(mesh)
        return len(self.doc["meshes"]) - 1

    def text(self):
        self.doc["buffers"] = [{"byteLength": len(self.data),
                                "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.data)).decode()}]
        return json.dumps(self.doc, indent=1, sort_keys=True) + "\n"


def quad_triangles(a, b, c, d, diagonal=0):
    """Quad a b c d (counter-clockwise) as two triangles, split along a-c (0) or b-d (1)."""
    return [(a, b, c), (a, c, d)] if diagonal == 0 else [(a, b, d), (b, c, d)]


def tube_rings(radii, heights, around, centre=(0.0, 0.0, 0.0)):
    """Rings of a tube along -y from `centre`: vertices (around + 1 a ring, the
    UV seam repeated), smooth radial normals, uvs; and the quads' triangles
    facing outwards."""
    positions, normals, uvs = [], [], []
    for r, (radius, h) in enumerate(zip(radii, heights)):
        for k in range(around + 1):
            a = 2.0 * math.pi * (k % around) / around
            positions.append([centre[0] + radius * math.cos(a), centre[1] - h, centre[2] + radius * math.sin(a)])
            normals.append([math.cos(a), 0.0, math.sin(a)])
            uvs.append([k / around, r / (len(radii) - 1)])
    triangles = []
    for r in range(len(radii) - 1):
        for k in range(around):
            a, b = r * (around + 1) + k, r * (around + 1) + k + 1
            c, d = b + around + 1, a + around + 1
            # Seen from outside, round (+angle) then down the tube (-y) is counter-clockwise.
            triangles += quad_triangles(a, b, c, d)
    return positions, normals, uvs, triangles


def tube():
    g = Gltf()
    rows = 10
    heights = [0.3 * r / rows for r in range(rows + 1)]
    positions, normals, uvs, triangles = tube_rings([0.06] * (rows + 1), heights, 24)
    g.doc["nodes"] = [{"name": "tube", "mesh": g.mesh("tube", positions, normals, uvs, triangles)}]
    g.doc["scenes"] = [{"nodes": [0]}]
    g.doc["scene"] = 0
    return g.text()


# The sleeve's rig, world space at rest: the arm hangs down (-y) from the
# shoulder joint; +z raises it towards +x.
SHOULDER = (0.12, 1.42, 0.0)
UPPER_ARM = (0.2, 1.40, 0.0)
ELBOW_DROP = 0.30
SLEEVE_LENGTH, SLEEVE_ROWS, SLEEVE_AROUND = 0.55, 20, 16


def quat(axis, degrees):
    s = math.sin(math.radians(degrees) / 2.0)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(math.radians(degrees) / 2.0)]


def smoothstep(x):
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def sleeve_geometry():
    heights = [SLEEVE_LENGTH * r / SLEEVE_ROWS for r in range(SLEEVE_ROWS + 1)]
    radii = [0.065 - 0.02 * h / SLEEVE_LENGTH for h in heights]
    positions, normals, uvs, triangles = tube_rings(radii, heights, SLEEVE_AROUND, UPPER_ARM)
    # The taper tilts the normals up the arm a little.
    tilt = 0.02 / SLEEVE_LENGTH
    normals = [normalize([n[0], tilt, n[2]]) for n in normals]
    return heights, positions, normals, uvs, triangles


def elbow_weight(h):
    """The forearm's share at distance h down the sleeve: 0 above 20 cm, 1 below 40 cm."""
    return smoothstep((h - 0.2) / 0.2)


def add_rig(g, mesh, vertex_heights):
    """Joints 0 shoulder, 1 upper_arm, 2 forearm under an Armature node;
    weights per vertex; inverse bind matrices; the raise_arm clip."""
    joints, weights = [], []
    for h in vertex_heights:
        w = f32(elbow_weight(h))
        joints += [1, 2, 0, 0]
        weights.append([f32(1.0 - w), w, 0.0, 0.0])
    prim = g.doc["meshes"][mesh]["primitives"][0]
    prim["attributes"]["JOINTS_0"] = g.ints(joints, "VEC4", UBYTE)
    prim["attributes"]["WEIGHTS_0"] = g.floats(weights, "VEC4")
    # upper_arm turned 180 degrees about z (as Blender's bones point along
    # their local +y, here down the arm); the forearm inherits it.
    rest_arm = quat((0.0, 0.0, 1.0), 180.0)
    g.doc["nodes"] = [
        {"name": "sleeve", "mesh": mesh, "skin": 0},
        {"name": "Armature", "children": [2]},
        {"name": "shoulder", "translation": list(SHOULDER), "children": [3]},
        {"name": "upper_arm", "translation": [UPPER_ARM[i] - SHOULDER[i] for i in range(3)], "rotation": rest_arm, "children": [4]},
        {"name": "forearm", "translation": [0.0, ELBOW_DROP, 0.0]},
    ]
    # Inverse rest world transforms: shoulder a translation; upper_arm and
    # forearm a half turn about z (x -> -x, y -> -y) after a translation.
    elbow = (UPPER_ARM[0], UPPER_ARM[1] - ELBOW_DROP, UPPER_ARM[2])

    def inverse_half_turn(t):
        return [-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, t[0], t[1], -t[2], 1]

    ibm = [[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -SHOULDER[0], -SHOULDER[1], -SHOULDER[2], 1], inverse_half_turn(UPPER_ARM), inverse_half_turn(elbow)]
    g.doc["skins"] = [{"name": "arm_rig", "joints": [2, 3, 4], "skeleton": 1, "inverseBindMatrices": g.floats(ibm, "MAT4")}]
    times = [[0.0], [1.0], [2.0]]
    t = g.floats(times, "SCALAR", bounds=True)
    raise_ = g.floats([quat((0.0, 0.0, 1.0), 180.0 + d) for d in (0.0, 60.0, 120.0)], "VEC4")
    bend = g.floats([quat((1.0, 0.0, 0.0), d) for d in (0.0, 5.0, 10.0)], "VEC4")
    g.doc["animations"] = [{
        "name": "raise_arm",
        "channels": [{"sampler": 0, "target": {"node": 3, "path": "rotation"}}, {"sampler": 1, "target": {"node": 4, "path": "rotation"}}],
        "samplers": [{"input": t, "output": raise_, "interpolation": "LINEAR"}, {"input": t, "output": bend, "interpolation": "LINEAR"}],
    }]
    g.doc["scenes"] = [{"nodes": [0, 1]}]
    g.doc["scene"] = 0


def skinned_sleeve():
    g = Gltf()
    heights, positions, normals, uvs, triangles = sleeve_geometry()
    mesh = g.mesh("sleeve", positions, normals, uvs, triangles)
    add_rig(g, mesh, [heights[i // (SLEEVE_AROUND + 1)] for i in range(len(positions))])
    return g.text()


FOLD_RING = 3
MAX_FOLD_CAPPED, MAX_FOLD_QUADS = 0.016, 0.08  # the painted sleeves' max_fold (fold_sleeve's docstring)
LIFT_QUADS = 0.3  # fold_sleeve_quads' lift_ratio (fold_sleeve's docstring); the capped sleeve's is the default 0.2


def fold_extras(max_fold, lift_ratio=None):
    fold = {"joint": "upper_arm", "relative_to": "shoulder", "from_degrees": 20, "to_degrees": 120,
            "curve": "ease_out", "max_fold": max_fold, "lift_side": [0, 1, 0]}
    if lift_ratio is not None:
        fold["lift_ratio"] = lift_ratio
    return {"gregfold_fold": fold}


def fold_sleeve(cap=True):
    """The sleeve painted and driven; with the cap it has triangles, _FOLD
    1 all round the ring; without it, tapering as fold_sleeve_taper's
    (taper_weight). Its max_fold: 1.6 cm with the cap, 8 cm without. No `reach` is written: the
    importer's default, 0.71 of the amount (docs/gltf.md#extras), applies.
    The area step's slide fades in over the band and holds the whole garment
    (docs/fold.md#area-hold), so without the cap 8 cm folds with G1 0.0011
    degrees and 0.04% drift in the shoulder sample, painted evenly (9 cm: G1
    0.012 degrees, 10 cm: 1.8% drift; painted as the taper, 8 cm: G1
    0.00061 degrees, 0.005% drift over a 9-frame raise); the capped sleeve (built as the limit surface, its
    patches half as long, placed 17% larger) folds 1.6 cm with G1 0.004
    degrees, and at 2 cm a reconnection fails (the shoulder sample's
    close-up at 135 degrees), at 2.5 cm G1 180 degrees (measured
    2026-12-15, docs/gltf.md#fixtures). Without the cap the lift_ratio is
    0.3 (the default 0.2 lifted the lip 2-3 px over the tucked cloth in the
    sample's 320 x 200 close-ups, read as a seam; 0.3 steps the outline out
    4-10 px; 0.4 a little more, with 3.4 times the posed limit surface's
    self-crossing pairs; 0.6 fails to reconnect from 105 degrees); the
    capped sleeve's 1.6 cm fails at 0.4 (G1 180 degrees), so it keeps the
    default."""
    g = Gltf()
    heights, positions, normals, uvs, triangles = sleeve_geometry()
    vertex_heights = [heights[i // (SLEEVE_AROUND + 1)] for i in range(len(positions))]
    if cap:
        close_wrist(positions, normals, uvs, triangles, vertex_heights)
    ring = FOLD_RING * (SLEEVE_AROUND + 1)

    def weight(i):
        if not ring <= i < ring + SLEEVE_AROUND + 1:
            return 0.0
        return 1.0 if cap else taper_weight(2.0 * math.pi * ((i - ring) % SLEEVE_AROUND) / SLEEVE_AROUND)

    fold = [[weight(i)] for i in range(len(positions))]
    mesh = g.mesh("sleeve", positions, normals, uvs, triangles, {"_FOLD": g.floats(fold, "SCALAR")}, fold_extras(MAX_FOLD_CAPPED) if cap else fold_extras(MAX_FOLD_QUADS, LIFT_QUADS))
    add_rig(g, mesh, vertex_heights)
    return g.text()


TAPER_AROUND, TAPER_RING = 12, 10  # fold_sleeve_taper: columns below its transition ring, which starts at this ring
# fold_sleeve_taper's max_fold and lift_ratio, fold_sleeve_quads': in the
# shoulder sample (limit build, patches half as long) 8 cm overhangs 0.62 and
# 0.73 at 90 and 180 degrees, layered share 10% and 13.5%; 9 cm holds (0.69
# and 0.83, 11% and 14%), 10 cm reaches G1 180 degrees at 180 (at 90 with
# lift_ratio 0.4), 12 cm at 90; 7 cm at 0.2 overhangs 0.53 and 0.63, layered
# 11% and 14% (measured 2026-12-15, docs/gltf.md#fixtures).
MAX_FOLD_TAPER, LIFT_TAPER = 0.08, 0.3


def taper_weight(a):
    """fold_sleeve_taper's _FOLD at angle a round the arm: 1 on its outer side
    (+x, on top once the arm is raised about +z), 0.4 underneath."""
    return 0.4 + 0.3 * (1.0 + math.cos(a))


def fold_sleeve_taper():
    """The painted sleeve narrowing as a modeller narrows one: 16 columns from
    the armhole to ring TAPER_RING, 12 below it to an open cuff, the 4 columns
    lost in one transition ring where each quarter's 4 quads above meet 3
    below as 3 quads and a triangle. Each quad beside a triangle is cut
    along the diagonal through the triangle's lower corner, so no triangle
    of the ring makes a convex quad with the triangle (the pairing leaves
    the 4 triangles as triangles, docs/gltf.md#quad-pairing). _FOLD is
    painted on the fourth ring from the top, tapering round it from 1 on
    top of the raised arm to 0.4 underneath (taper_weight), so the fold is
    deep on top and shallow underneath; the rig, clip and driver are
    fold_sleeve_quads' (max_fold MAX_FOLD_TAPER, lift_ratio LIFT_TAPER)."""
    g = Gltf()
    heights = [SLEEVE_LENGTH * r / SLEEVE_ROWS for r in range(SLEEVE_ROWS + 1)]
    radii = [0.065 - 0.02 * h / SLEEVE_LENGTH for h in heights]
    tilt = 0.02 / SLEEVE_LENGTH
    positions, normals, uvs, fold, vertex_heights, start = [], [], [], [], [], []
    for r, (radius, h) in enumerate(zip(radii, heights)):
        around = SLEEVE_AROUND if r <= TAPER_RING else TAPER_AROUND
        start.append(len(positions))
        for k in range(around + 1):
            a = 2.0 * math.pi * (k % around) / around
            positions.append([UPPER_ARM[0] + radius * math.cos(a), UPPER_ARM[1] - h, UPPER_ARM[2] + radius * math.sin(a)])
            normals.append(normalize([math.cos(a), tilt, math.sin(a)]))
            uvs.append([k / around, r / SLEEVE_ROWS])
            fold.append([taper_weight(a) if r == FOLD_RING else 0.0])
            vertex_heights.append(h)
    triangles = []
    for r in range(SLEEVE_ROWS):
        top, bottom = start[r], start[r + 1]
        if r != TAPER_RING:
            around = SLEEVE_AROUND if r < TAPER_RING else TAPER_AROUND
            for k in range(around):
                triangles += quad_triangles(top + k, top + k + 1, bottom + k + 1, bottom + k)
            continue
        for q in range(4):
            t = [top + 4 * q + j for j in range(5)]
            b = [bottom + 3 * q + j for j in range(4)]
            triangles += quad_triangles(t[0], t[1], b[1], b[0], 0)  # cut t0-b1
            triangles.append((t[1], t[2], b[1]))
            triangles += quad_triangles(t[2], t[3], b[2], b[1], 1)  # cut t3-b1
            triangles += quad_triangles(t[3], t[4], b[3], b[2], 0)
    mesh = g.mesh("sleeve", positions, normals, uvs, triangles, {"_FOLD": g.floats(fold, "SCALAR")},
                  fold_extras(MAX_FOLD_TAPER, LIFT_TAPER))
    add_rig(g, mesh, vertex_heights)
    return g.text()


def close_wrist(positions, normals, uvs, triangles, vertex_heights):
    # The wrist closed by a flat fan about a centre vertex, facing down the
    # arm: its rim is the last ring again with the cap's normal (split
    # normals, a crease, as an exporter writes a hard edge).
    last = SLEEVE_ROWS * (SLEEVE_AROUND + 1)
    rim = len(positions)
    for k in range(SLEEVE_AROUND + 1):
        positions.append(list(positions[last + k]))
        normals.append([0.0, -1.0, 0.0])
        uvs.append([0.5 + 0.5 * math.cos(2.0 * math.pi * k / SLEEVE_AROUND), 0.5 + 0.5 * math.sin(2.0 * math.pi * k / SLEEVE_AROUND)])
        vertex_heights.append(SLEEVE_LENGTH)
    centre = len(positions)
    positions.append([UPPER_ARM[0], UPPER_ARM[1] - SLEEVE_LENGTH, UPPER_ARM[2]])
    normals.append([0.0, -1.0, 0.0])
    uvs.append([0.5, 0.5])
    vertex_heights.append(SLEEVE_LENGTH)
    for k in range(SLEEVE_AROUND):
        triangles.append((rim + k, rim + k + 1, centre))


def fold_height(x, y):
    """The drape's folds: ridges about 13 cm apart that wander and deepen down the cloth."""
    phase = 2.0 * math.pi * x / 0.13 + 1.0 * math.sin(2.0 * math.pi * y / 0.3)
    return 0.035 * math.sin(phase) * (0.6 + 0.4 * math.cos(2.0 * math.pi * y / 0.7))


def folded_grid():
    g = Gltf()
    n, cell = 40, 0.03
    positions, normals, uvs = [], [], []
    e = 1e-4
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = i * cell, -j * cell
            positions.append([x, 1.5 + y, fold_height(x, y)])
            dx = (fold_height(x + e, y) - fold_height(x - e, y)) / (2 * e)
            dy = (fold_height(x, y + e) - fold_height(x, y - e)) / (2 * e)
            normals.append(normalize([-dx, -dy, 1.0]))
            uvs.append([i / n, j / n])
    triangles = []
    for j in range(1, n + 1):
        for i in range(n):
            # Rows j and j - 1 (above it), counter-clockwise seen from +z:
            # across (+x), then up (+y).
            a = j * (n + 1) + i
            b, c, d = a + 1, a + 1 - (n + 1), a - (n + 1)
            triangles += quad_triangles(a, b, c, d, (i * 31 + j * 17) % 5 < 2)
    g.doc["nodes"] = [{"name": "drape", "mesh": g.mesh("drape", positions, normals, uvs, triangles)}]
    g.doc["scenes"] = [{"nodes": [0]}]
    g.doc["scene"] = 0
    return g.text()


def uv_sphere():
    g = Gltf()
    segments, rings, radius = 16, 12, 0.1
    positions, normals, uvs = [], [], []

    def vertex(ring, k, u=None):
        theta = math.pi * ring / rings
        a = 2.0 * math.pi * (k % segments) / segments
        n = [math.sin(theta) * math.cos(a), math.cos(theta), math.sin(theta) * math.sin(a)]
        if ring in (0, rings):
            n = [0.0, 1.0 if ring == 0 else -1.0, 0.0]
        positions.append([radius * c for c in n])
        normals.append(n)
        uvs.append([k / segments if u is None else u, ring / rings])
        return len(positions) - 1

    grid = {(r, k): vertex(r, k) for r in range(1, rings) for k in range(segments + 1)}
    triangles = []
    for k in range(segments):
        top = vertex(0, k, (k + 0.5) / segments)
        bottom = vertex(rings, k, (k + 0.5) / segments)
        # Outward faces, counter-clockwise seen from outside as the quads' a b c d.
        triangles.append((top, grid[(1, k + 1)], grid[(1, k)]))
        triangles.append((bottom, grid[(rings - 1, k)], grid[(rings - 1, k + 1)]))
        for r in range(1, rings - 1):
            a, b = grid[(r, k)], grid[(r, k + 1)]
            c, d = grid[(r + 1, k + 1)], grid[(r + 1, k)]
            triangles += quad_triangles(a, b, c, d)
    g.doc["nodes"] = [{"name": "sphere", "mesh": g.mesh("sphere", positions, normals, uvs, triangles)}]
    g.doc["scenes"] = [{"nodes": [0]}]
    g.doc["scene"] = 0
    return g.text()


FIXTURES = {"tube.gltf": tube, "skinned_sleeve.gltf": skinned_sleeve, "folded_grid.gltf": folded_grid, "uv_sphere.gltf": uv_sphere,
            "fold_sleeve.gltf": fold_sleeve, "fold_sleeve_quads.gltf": lambda: fold_sleeve(cap=False),
            "fold_sleeve_taper.gltf": fold_sleeve_taper}


def write_all(folder):
    folder.mkdir(parents=True, exist_ok=True)
    for name, make in FIXTURES.items():
        (folder / name).write_text(make())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DATA)
    parser.add_argument("--check", action="store_true", help="regenerate into a temporary folder and compare with --out")
    args = parser.parse_args()
    if not args.check:
        write_all(args.out)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        write_all(Path(tmp))
        stale = [name for name in FIXTURES
                 if not (args.out / name).is_file() or (args.out / name).read_bytes() != (Path(tmp) / name).read_bytes()]
    for name in stale:
        print(f"{args.out / name}: differs from what {GENERATOR} writes (run it to regenerate)", file=sys.stderr)
    if not stale:
        print(f"{len(FIXTURES)} fixtures in {args.out} match {GENERATOR}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
