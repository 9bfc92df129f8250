"""voussoir: masonry shell structures with discrete equivalence classes.

    import voussoir
    m = voussoir.evaluate("shell.obj")                      # contacts found from the geometry
    m = voussoir.evaluate("shell.obj", base_mesh="base.obj")  # the paper's per-edge contacts
    m = voussoir.evaluate([{"name": "b1", "vertices": V1, "faces": F1}, ...])
    m["summary"]["G_max"], m["contacts"]["G"]               # numpy arrays per contact

build() and run() are thin calls of `voussoir build` and `voussoir run`.
"""

from ._core import InputError, build, evaluate, run

__all__ = ["InputError", "build", "evaluate", "run"]
