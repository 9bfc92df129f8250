"""Checking an assembly the way a COMPAS user holds it: a list of blocks, each with its
vertices and faces (as compas.datastructures.Mesh.to_vertices_and_faces() gives them), and
the worst contacts found from the geometry.

    PYTHONPATH=build/python python3 -m pytest examples/python
"""

import numpy as np

import voussoir


def brick(x, y, z, lx=2.0, ly=1.0, lz=0.5):
    """A box brick as vertices and faces, faces counter-clockwise seen from outside."""
    vertices = [[x + lx * (k & 1), y + ly * ((k >> 1) & 1), z + lz * (k >> 2)] for k in range(8)]
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    return vertices, faces


def test_running_bond_wall():
    # Two courses of a running-bond wall: the upper bricks are shifted by half a brick, so
    # each rests on two lower ones.
    blocks = []
    for course in range(2):
        shift = 1.0 * course
        for i in range(3 - course):
            vertices, faces = brick(shift + 2.0 * i, 0.0, 0.5 * course)
            blocks.append({"name": f"course {course}, brick {i}", "vertices": vertices,
                           "faces": faces})
    m = voussoir.evaluate(blocks)
    # Lower course: 2 head joints; upper course: 1 head joint and 2 x 2 bed joints.
    assert m["contact_count"] == 2 + 1 + 4
    assert m["summary"]["G_max"] == 0 and m["summary"]["O_max"] == 0
    worst = np.argsort(-m["contacts"]["C_deg"])[:3]
    for k in worst:
        i, j = m["contacts"]["elements"][k]
        assert m["element_names"][i] != m["element_names"][j]
