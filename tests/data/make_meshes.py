"""Writes the tiny mesh files the mesh_io tests read (run from anywhere; outputs are committed).

Each file is written as text by hand, so the tests check assimp's reading against geometry we
state here: a unit quad in z = 0 (OBJ, with uvs and normals), a tetrahedron without normals
(PLY), the same tetrahedron with facet normals (STL), a triangle moved by a node translation
(glTF 2.0, embedded buffer), an OBJ with only a line (no triangles) and a corrupt glTF.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent

TETRA = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
# Counter-clockwise seen from outside.
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def write_obj() -> None:
    (HERE / "quad.obj").write_text(
        "# unit quad in z = 0, one polygon (assimp triangulates it)\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "vn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
    )
    (HERE / "lines.obj").write_text("# only a line: no triangles\nv 0 0 0\nv 1 0 0\nl 1 2\n")


def write_ply() -> None:
    lines = [
        "ply",
        "format ascii 1.0",
        "comment tetrahedron without normals",
        f"element vertex {len(TETRA)}",
        "property float x",
        "property float y",
        "property float z",
        f"element face {len(TETRA_FACES)}",
        "property list uchar int vertex_indices",
        "end_header",
    ]
    lines += [" ".join(f"{c:g}" for c in v) for v in TETRA]
    lines += ["3 " + " ".join(str(i) for i in f) for f in TETRA_FACES]
    (HERE / "tetra.ply").write_text("\n".join(lines) + "\n")


def cross(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def write_stl() -> None:
    out = ["solid tetra"]
    for f in TETRA_FACES:
        p0, p1, p2 = (TETRA[i] for i in f)
        n = cross(tuple(b - a for a, b in zip(p0, p1)), tuple(b - a for a, b in zip(p0, p2)))
        length = sum(c * c for c in n) ** 0.5
        out.append("  facet normal " + " ".join(f"{c / length:.6f}" for c in n))
        out.append("    outer loop")
        out += ["      vertex " + " ".join(f"{c:g}" for c in p) for p in (p0, p1, p2)]
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid tetra")
    (HERE / "tetra.stl").write_text("\n".join(out) + "\n")


def write_gltf() -> None:
    positions = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    indices = [0, 1, 2]
    blob = b"".join(struct.pack("<3f", *p) for p in positions)
    index_offset = len(blob)
    blob += struct.pack("<3H", *indices) + b"\0\0"  # pad to 4 bytes
    gltf = {
        "asset": {"version": "2.0", "generator": "envmap tests/data/make_meshes.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [1.0, 2.0, 3.0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [
            {
                "byteLength": len(blob),
                "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode(),
            }
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": index_offset, "target": 34962},
            {"buffer": 0, "byteOffset": index_offset, "byteLength": 6, "target": 34963},
        ],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": 3,
                "type": "VEC3",
                "min": [0.0, 0.0, 0.0],
                "max": [1.0, 1.0, 0.0],
            },
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
    }
    (HERE / "triangle.gltf").write_text(json.dumps(gltf, indent=1) + "\n")
    (HERE / "corrupt.gltf").write_text(
        '{"asset": {"version": "2.0"}, "meshes": [ this is not json\n'
    )


if __name__ == "__main__":
    write_obj()
    write_ply()
    write_stl()
    write_gltf()
