"""Where things are, OBJ reading and atomic writes, for the Python commands of scripts/ (the bash ones have
the same paths in scripts/lib/common.sh):

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib"))
    from voussoir_scripts import ROOT, build_dir, voussoir_binary, data_dir, read_obj

Standard library only.
"""

import math
import os
from typing import Callable, List, NamedTuple

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FETCHED_DATA_DIR = os.path.join(ROOT, "data", "upstream")
DATA_HINT = "the authors' data is absent: run scripts/get-data or set VOUSSOIR_DATA_DIR"


def build_dir():
    """$BUILD_DIR (a relative one is taken from the repository root), else <root>/build."""
    return os.path.join(ROOT, os.environ.get("BUILD_DIR") or "build")


def voussoir_binary():
    """<build dir>/tools/voussoir."""
    return os.path.join(build_dir(), "tools", "voussoir")


def data_dir():
    """The paper authors' data: $VOUSSOIR_DATA_DIR when set and not empty, else data/upstream
    when it exists (scripts/get-data puts it there), else ../shared/data/upstream beside the
    repository when it exists (this workplace's copy), else data/upstream."""
    env = os.environ.get("VOUSSOIR_DATA_DIR")
    if env:
        return env
    shared = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "upstream"))
    if not os.path.isdir(FETCHED_DATA_DIR) and os.path.isdir(shared):
        return shared
    return FETCHED_DATA_DIR


class Obj(NamedTuple):
    vertices: List[tuple]  # each the coordinates of its `v` line, as `number`s
    faces: List[List[int]]  # 0-based vertex indices of each `f` line


def read_obj(path, number: Callable[[str], object] = float) -> Obj:
    """The vertices and polygon faces of an OBJ file: `v x y z [w]` (coordinates converted by
    `number`, e.g. float or Fraction for exact ones), `f` with `i`, `i/t`, `i//n` or `i/t/n`
    and negative (relative) indices; comments (#...), other statements and a UTF-8 byte-order
    mark are ignored. Raises ValueError naming the file and line on a bad `v` or `f` line."""
    vertices, faces = [], []
    with open(path, encoding="utf-8-sig") as f:
        for number_of_line, line in enumerate(f, 1):
            t = line.split("#", 1)[0].split()
            if not t or t[0] not in ("v", "f"):
                continue
            try:
                if t[0] == "v":
                    if len(t) < 4:
                        raise ValueError("a vertex needs three coordinates")
                    vertices.append(tuple(number(x) for x in t[1:4]))
                else:
                    faces.append([_index(x.split("/")[0], len(vertices)) for x in t[1:]])
            except (ValueError, ArithmeticError) as e:
                raise ValueError(f"{path}:{number_of_line}: {e}: {line.strip()}") from None
    return Obj(vertices, faces)


def _index(token: str, vertex_count: int) -> int:
    """0-based index of an `f` line's vertex reference (k > 0: the k-th vertex of the file; k < 0:
    the |k|-th last read so far)."""
    k = int(token)
    if k > 0:
        return k - 1
    if k == 0 or vertex_count + k < 0:
        raise ValueError(f"vertex index {k} out of range ({vertex_count} vertices so far)")
    return vertex_count + k


def face_count(path) -> int:
    """The number of `f` lines of an OBJ file."""
    return len(read_obj(path).faces)


def upstream_run_dir(data) -> str:
    """The authors' code run on our machines: $VOUSSOIR_UPSTREAM_RUN_DIR, else upstream-run/
    beside the data directory `data` (as tests/support/data_dirs.h)."""
    return os.environ.get("VOUSSOIR_UPSTREAM_RUN_DIR") or os.path.join(data, "..", "upstream-run")


def mean_side_length(vertices, faces) -> float:
    """The mean length in the xy plane of every side of every face (a side shared by two faces
    counts twice), in face order: a tiling's edge length, as scripts/fig12 and the studies
    scale tiling files by it."""
    total, count = 0.0, 0
    for face in faces:
        for k in range(len(face)):
            a, b = vertices[face[k]], vertices[face[(k + 1) % len(face)]]
            total += math.hypot(a[0] - b[0], a[1] - b[1])
            count += 1
    return total / count


def write_text_atomically(path, text):
    """Writes text to path in one step (a temporary file beside it, renamed over it), making
    its folder when needed: a reader sees the old file or the whole new one."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    os.replace(tmp, path)

