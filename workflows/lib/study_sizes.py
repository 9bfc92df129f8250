"""How big a run of a study is, and what it asks of a machine (threads, memory, wall time).

N is known exactly for a base mesh (its faces). For a surface and a tiling it is estimated
before anything runs: the surface's area over the mean area of one tile on it (the tiling's
mean polygon area × scale²; ARAP keeps areas on average). Tiles dropped at the boundary make
the estimate a little high, which is the safe side. A built-in surface and a named tiling are
written to a temporary file by the voussoir binary to be measured (milliseconds).

resources_for(N) is the rule docs/studies.md states, from the measurements of
docs/hardening.md (build + evaluate: 48 MiB at N 1 077, 1.8 GiB at N 56 877) and
docs/reproducing.md (Fig. 16's Blob at N 6 276: 10.6 min, most of it merging), with
room for the mesh optimisation, the exhaustive merge and the equilibrium's LPs.
"""

import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "lib"))
from voussoir_scripts import mean_side_length, read_obj  # noqa: E402


def resources_for(n):
    """{threads, mem_mb, runtime (minutes)} for a run of about n elements: one thread below
    400 elements (the stages' parallel loops do not pay), two below 2 000, four below 8 000,
    else eight; 1 GiB + 0.5 MiB per element; 15 min + 10 min per thousand + 3 min per
    thousand squared (the merge's trials grow with N and with K_S)."""
    threads = 1 if n < 400 else 2 if n < 2000 else 4 if n < 8000 else 8
    thousands = n / 1000
    return {"threads": threads, "mem_mb": int(1024 + math.ceil(0.5 * n)),
            "runtime": int(math.ceil(15 + 10 * thousands + 3 * thousands ** 2))}


def number_text(x):
    """A number as `voussoir` is given it: integers without a point, else the shortest form
    that reads back as the same double."""
    return str(int(x)) if float(x).is_integer() else repr(float(x))


def surface_command(voussoir, surface, output):
    """`voussoir surface KIND --param value ... -o OUTPUT` for a built-in surface entry
    ({"builtin": kind, "parameters": {...}})."""
    cmd = [voussoir, "surface", surface["builtin"]]
    for key, value in sorted(surface["parameters"].items()):
        cmd += [f"--{key}", number_text(value)]
    return cmd + ["-o", output]


def polygon_area(points):
    """Area of a planar polygon in 3-D (its vector area's length)."""
    sx = sy = sz = 0.0
    x0, y0, z0 = points[0]
    for (x1, y1, z1), (x2, y2, z2) in zip(points[1:], points[2:]):
        ax, ay, az = x1 - x0, y1 - y0, z1 - z0
        bx, by, bz = x2 - x0, y2 - y0, z2 - z0
        sx += ay * bz - az * by
        sy += az * bx - ax * bz
        sz += ax * by - ay * bx
    return 0.5 * math.sqrt(sx * sx + sy * sy + sz * sz)


def mesh_measures(path):
    """(total area, mean polygon area, mean side length, faces) of a polygon OBJ. The side
    length (of a tiling, in the xy plane) is averaged over every side of every face, as
    scripts/fig12 computes it."""
    vertices, faces = read_obj(path)
    if not faces:
        raise ValueError(f"{path}: no faces")
    total = 0.0
    for face in faces:  # in order (not sum(), whose float rounding differs across Pythons)
        total += polygon_area([vertices[i] for i in face])
    return total, total / len(faces), mean_side_length(vertices, faces), len(faces)


class Sizes:
    """The measurements a study needs, each made once."""

    def __init__(self, voussoir):
        self.voussoir = voussoir
        self._cache = {}

    def _once(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def faces(self, path):
        return self._once(("faces", path), lambda: len(read_obj(path).faces))

    def file_area(self, path):
        return self._once(("area", path), lambda: mesh_measures(path)[0])

    def tiling_file(self, path):
        """(mean side length, mean tile area) of a tiling OBJ."""
        return self._once(("tiling", path), lambda: mesh_measures(path)[2:0:-1])

    def builtin_area(self, kind, parameters):
        surface = {"builtin": kind, "parameters": parameters}
        key = ("builtin", kind, tuple(sorted(parameters.items())))
        return self._once(key, lambda: self._written(
            lambda out: surface_command(self.voussoir, surface, out))[0])

    def archimedean(self, name):
        """(mean side length, mean tile area) of a named tiling at unit edges."""
        return self._once(("archimedean", name), lambda: self._written(
            lambda out: [self.voussoir, "tiling", name, "--size", "12,12", "-o", out])[2:0:-1])

    def _written(self, command):
        """mesh_measures of the OBJ that command(path) writes into a temporary file."""
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "mesh.obj")
            subprocess.run(command(out), check=True, capture_output=True)
            return mesh_measures(out)
