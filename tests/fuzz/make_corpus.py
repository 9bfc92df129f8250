#!/usr/bin/python3
"""Writes the seed corpora of tests/fuzz/corpus/TARGET/: small valid and near-valid inputs.
Run from anywhere; rewrites the files it makes (scripts/fuzz adds what libFuzzer finds to a
separate working corpus, not here)."""
import json
import math
import os

here = os.path.dirname(os.path.abspath(__file__))


def write(target, name, text):
    with open(os.path.join(here, "corpus", target, name), "w", newline="") as f:
        f.write(text)


def obj(vertices, faces, extra=""):
    lines = ["v %r %r %r" % tuple(v) for v in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    return extra + "\n".join(lines) + "\n"


# --- obj ------------------------------------------------------------------------------------
tri = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
write("obj", "triangle.obj", obj(tri, [[0, 1, 2]]))
write("obj", "attributes.obj",
      "# comment\nmtllib a.mtl\nv 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvn 0 0 1\ns off\nusemtl m\nl 1 2\n"
      "f 1/1/1 2/2/1 3//1 4/1\n")
write("obj", "relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -1 -2\n")
write("obj", "groups.obj",
      "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng second part\nv 0 0 1\nf 1 2 4\n"
      "g\nf 2 3 4\n")
write("obj", "numbers.obj",
      "v 1e-3 -2.5E+2 +.5\r\nv 0x1p3 1. -0\r\nv 7 8 9\r\nf 1 2 3\r\n")
write("obj", "bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n")
write("obj", "out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nf -4 1 2\n")
write("obj", "nan.obj", "v nan 0 0\nv inf 0 0\nv 0 1e999 0\nf 1 2 3\n")
write("obj", "nonmanifold.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")
write("obj", "repeated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1\nf 1 2\n")
write("obj", "empty.obj", "# nothing\n")

# --- tiling ---------------------------------------------------------------------------------


def grid(n):
    vs = [(i, j, 0) for j in range(n + 1) for i in range(n + 1)]
    fs = [[j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1,
           (j + 1) * (n + 1) + i] for j in range(n) for i in range(n)]
    return vs, fs


vs, fs = grid(2)
write("tiling", "squares.obj", obj(vs, fs))
write("tiling", "clockwise.obj", obj(vs, [list(reversed(f)) if k % 2 else f
                                           for k, f in enumerate(fs)]))
hexagon = [(math.cos(k * math.pi / 3), math.sin(k * math.pi / 3), 0) for k in range(6)]
write("tiling", "hexagon_fan.obj", obj([(0, 0, 0)] + hexagon,
                                       [[0, 1 + k, 1 + (k + 1) % 6] for k in range(6)]))
write("tiling", "hexagon.obj", obj(hexagon, [list(range(6))]))
write("tiling", "not_flat.obj", obj([(0, 0, 0), (1, 0, 0), (1, 1, 0.5), (0, 1, 0)],
                                     [[0, 1, 2, 3]]))
write("tiling", "overlap.obj", obj([(0, 0, 0), (2, 0, 0), (2, 2, 0), (0, 2, 0), (1, 1, 0),
                                    (3, 1, 0), (3, 3, 0), (1, 3, 0)],
                                   [[0, 1, 2, 3], [4, 5, 6, 7]]))
write("tiling", "folded.obj", obj([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 0)],
                                  [[0, 1, 2], [0, 1, 4]]))
write("tiling", "bowtie.obj", obj([(0, 0, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0), (0, -1, 0)],
                                  [[0, 1, 2], [0, 3, 4]]))
write("tiling", "zero_area.obj", obj([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0)],
                                     [[0, 1, 2], [0, 2, 3]]))

# --- structure ------------------------------------------------------------------------------


def prism(poly, normal_offset=0.1, z=0.0):
    """A prism over a counter-clockwise polygon in z = 0: bottom, top and one side per edge."""
    n = len(poly)
    vs = [(x, y, z - normal_offset) for x, y in poly] + [(x, y, z + normal_offset)
                                                         for x, y in poly]
    fs = [list(reversed(range(n))), [n + k for k in range(n)]]
    fs += [[k, (k + 1) % n, n + (k + 1) % n, n + k] for k in range(n)]
    return vs, fs


def union(parts):
    vs, fs = [], []
    for pv, pf in parts:
        fs += [[len(vs) + i for i in f] for f in pf]
        vs += pv
    return vs, fs


squares = [[(0, 0), (1, 0), (1, 1), (0, 1)], [(1, 0), (2, 0), (2, 1), (1, 1)]]
s_vs, s_fs = union([prism(q) for q in squares])
b_vs = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1, 0), (2, 1, 0)]
b_fs = [[0, 1, 4, 3], [1, 2, 5, 4]]
write("structure", "two_prisms_base.obj", obj(s_vs, s_fs) + "#base\n" + obj(b_vs, b_fs))
write("structure", "two_prisms.obj", obj(s_vs, s_fs))
write("structure", "two_prisms_nef.obj", "#nef\n" + obj(s_vs, s_fs))
write("structure", "two_prisms_convex_base.obj",
      "#convex\n" + obj(s_vs, s_fs) + "#base\n" + obj(b_vs, b_fs))
# The shared side tilted in the first element (1.02 at the bottom, 0.98 at the top) and upright
# in the second: a contact with both a gap and an overlap.
cube_fs = prism([(0, 0), (1, 0), (1, 1), (0, 1)])[1]
wedge_vs = [(0, 0, -0.1), (1.02, 0, -0.1), (1.02, 1, -0.1), (0, 1, -0.1),
            (0, 0, 0.1), (0.98, 0, 0.1), (0.98, 1, 0.1), (0, 1, 0.1)]
other_vs = prism([(1, 0), (2, 0), (2, 1), (1, 1)])[0]
t_vs, t_fs = union([(wedge_vs, cube_fs), (other_vs, cube_fs)])
write("structure", "gap_overlap_base.obj", obj(t_vs, t_fs) + "#base\n" + obj(b_vs, b_fs))
write("structure", "gap_overlap.obj", obj(t_vs, t_fs))
tri_vs, tri_fs = prism([(0, 0), (1, 0), (0, 1)])
write("structure", "triangle_base.obj",
      obj(tri_vs, tri_fs) + "#base\n" + obj([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [[0, 1, 2]]))
l_shape = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
write("structure", "l_shape.obj", obj(*prism(l_shape)))
write("structure", "l_shape_convex.obj", "#convex\n" + obj(*prism(l_shape)))
write("structure", "count_mismatch_base.obj",
      obj(*prism(squares[0])) + "#base\n" + obj(b_vs, b_fs))
write("structure", "flat.obj", obj([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)],
                                   [[0, 1, 2], [1, 3, 2], [0, 2, 1], [1, 2, 3]]))

# --- blocks_json ----------------------------------------------------------------------------


def cube(o):
    vs, fs = prism([(o, 0), (o + 1, 0), (o + 1, 1), (o, 1)], 0.5)
    return {"vertices": [list(v) for v in vs], "faces": fs}


write("blocks_json", "two_cubes.json", json.dumps({"blocks": [cube(0), cube(1)]}))
write("blocks_json", "named.json",
      json.dumps({"blocks": [dict(cube(0), name="a"), dict(cube(1), name="b")]}, indent=1))
write("blocks_json", "missing_faces.json", '{"blocks": [{"vertices": [[0, 0, 0]]}]}')
write("blocks_json", "bad_index.json",
      '{"blocks": [{"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0, 1, 3], [0, 1.5, 2]]}]}')
write("blocks_json", "negative_index.json",
      '{"blocks": [{"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0, -1, 2]]}]}')
write("blocks_json", "huge.json",
      '{"blocks": [{"name": 7, "vertices": [[1e999,0,0],[1,0,0],[0,1,0]], '
      '"faces": [[0, 1, 2]]}]}')
write("blocks_json", "not_blocks.json", '[{"blocks": []}, null, true, "x", 1e5]')
write("blocks_json", "short_face.json",
      '{"blocks": [{"vertices": [[0,0,0],[1,0,0]], "faces": [[0, 1]]}], "extra": {}}')
write("blocks_json", "broken.json", '{"blocks": [{"vertices": [[0,0,0],')
