"""The Python module: evaluate from files and from block lists (the same numbers as the
command line), per-contact numpy arrays, clear errors, and the thin build call."""

import json
import os
import subprocess

import numpy as np
import pytest

import voussoir

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The authors' data: $VOUSSOIR_DATA_DIR, else data/upstream (where scripts/get-data puts it).
DATA = os.environ.get("VOUSSOIR_DATA_DIR") or (
    os.path.join(ROOT, "data", "upstream")
    if os.path.isdir(os.path.join(ROOT, "data", "upstream")) else None)
FACES = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]


def box(x0, z0=0.0):
    """The corners of the unit box at (x0, 0, z0), index k = x + 2y + 4z."""
    return np.array([[x0 + (k & 1), (k >> 1) & 1, z0 + (k >> 2)] for k in range(8)], dtype=float)


def test_block_list_gives_contacts_and_arrays():
    blocks = [{"name": "left", "vertices": box(0), "faces": FACES},
              {"name": "right", "vertices": box(1.1), "faces": FACES}]
    m = voussoir.evaluate(blocks)
    assert m["definition"] == "rigorous"
    assert m["element_count"] == 2 and m["contact_count"] == 1
    assert m["element_names"] == ["left", "right"]
    c = m["contacts"]
    assert c["elements"].tolist() == [[0, 1]]
    assert c["base_edge"].tolist() == [-1]
    np.testing.assert_allclose(c["position"], [[1.05, 0.5, 0.5]])
    # A 1 x 1 x 0.1 slab between two unit boxes: G = 0.1 of the mean volume, exactly rounded.
    assert c["G"].dtype == np.float64
    assert c["G"][0] == pytest.approx(0.1, rel=1e-14)
    assert m["summary"]["G_max"] == c["G"][0]
    assert m["summary"]["eq3"] is False  # G_max 0.1 > 0.05


def test_pairs_and_files_agree_with_the_command_line(tmp_path):
    pairs = [(box(0), FACES), (box(1), FACES), (box(0, 1.0).tolist(), FACES)]
    m = voussoir.evaluate(pairs)
    assert m["contact_count"] == 2  # beside, and on top of the first
    obj = tmp_path / "blocks.obj"
    with open(obj, "w") as f:
        for b, (v, _) in enumerate(pairs):
            for p in np.asarray(v):
                f.write("v %r %r %r\n" % tuple(p))
        for b in range(len(pairs)):
            for face in FACES:
                f.write("f " + " ".join(str(i + 1 + 8 * b) for i in face) + "\n")
    from_file = voussoir.evaluate(str(obj))
    cli = tmp_path / "m.json"
    voussoir_bin = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"), "tools", "voussoir")
    if os.path.exists(voussoir_bin):
        subprocess.run([voussoir_bin, "evaluate", "--structure", str(obj), "--quiet",
                        "--json", str(cli)], check=True)
        with open(cli) as f:
            j = json.load(f)
        for key in ("C_max_deg", "G_avg", "O_max"):
            assert from_file["summary"][key] == j["summary"][key] == m["summary"][key]


def test_bad_input_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="vertices must be an \\(n, 3\\) array"):
        voussoir.evaluate([{"vertices": [[0, 0], [1, 0]], "faces": []}])
    with pytest.raises(ValueError, match="face index 9 is not one of its 8 vertices"):
        voussoir.evaluate([(box(0), [[0, 1, 9]])])
    with pytest.raises(ValueError, match="definition must be"):
        voussoir.evaluate([(box(0), FACES)], definition="paper")
    with pytest.raises(voussoir.InputError, match="file not found"):
        voussoir.evaluate(str(tmp_path / "missing.obj"))
    with pytest.raises(ValueError, match="upstream definition needs"):
        voussoir.evaluate([(box(0), FACES), (box(1), FACES)], definition="upstream")


def test_non_convex_block_is_its_solid():
    # An L-shaped prism ([0,2]^2 without [1,2]^2, height 1, volume 3) and a unit box whose
    # face x = 1.9 reaches 0.1 into the L's lower arm: overlap 0.1, V = (3 + 1) / 2.
    ring = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    vertices = [(x, y, z) for z in (0.0, 1.0) for (x, y) in ring]
    faces = [[5, 4, 3, 2, 1, 0], [6, 7, 8, 9, 10, 11]]
    faces += [[k, (k + 1) % 6, 6 + (k + 1) % 6, 6 + k] for k in range(6)]
    blocks = [(np.array(vertices, dtype=float), faces), (box(1.9), FACES)]
    m = voussoir.evaluate(blocks)
    assert m["solid_elements"] == 1
    assert m["mean_element_volume"] == 2.0
    assert m["summary"]["O_max"] == pytest.approx(0.05, rel=1e-14)
    with pytest.raises(voussoir.InputError, match="element 1 is not convex"):
        voussoir.evaluate(blocks, elements="convex")
    hull = voussoir.evaluate(blocks, max_concavity=1.0)  # the hull also lacks a corner triangle
    assert hull["solid_elements"] == 0 and hull["mean_element_volume"] == 2.25
    with pytest.raises(ValueError, match="elements must be"):
        voussoir.evaluate(blocks, elements="hull")


@pytest.mark.skipif(not DATA, reason="the authors' data is absent: run scripts/get-data or set "
                    "VOUSSOIR_DATA_DIR")
def test_authors_shell_with_and_without_base_mesh():
    d = os.path.join(DATA, "result", "fig_17_fabrication", "Dome")
    shell = os.path.join(d, "shell_structure_optimized.obj")
    with_base = voussoir.evaluate(shell, base_mesh=os.path.join(d, "base_mesh_optimized.obj"))
    alone = voussoir.evaluate(shell)
    assert with_base["contact_count"] == alone["contact_count"] == 76
    for key in ("C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"):
        assert with_base["summary"][key] == alone["summary"][key]
    upstream = voussoir.evaluate(shell, base_mesh=os.path.join(d, "base_mesh_optimized.obj"),
                                 definition="upstream")
    assert upstream["definition"] == "upstream"


def dome_grid(path, n=4):
    """An n x n grid of quads on the dome z = -(x² + y²) / 20, written to path."""
    with open(path, "w") as f:
        for j in range(n + 1):
            for i in range(n + 1):
                x, y = i - n / 2, j - n / 2
                f.write(f"v {x} {y} {-(x * x + y * y) / 20}\n")
        for j in range(n):
            for i in range(n):
                v = lambda a, b: b * (n + 1) + a + 1
                f.write(f"f {v(i, j)} {v(i + 1, j)} {v(i + 1, j + 1)} {v(i, j + 1)}\n")


def test_build_merges_to_a_template_count(tmp_path):
    base = tmp_path / "grid.obj"
    dome_grid(base)
    r = voussoir.build(str(base), thickness=0.3, ke=1, kd=2, target_templates=2,
                       out=str(tmp_path / "out"))
    assert r["N"] == 16 and r["K_S"] == 2
    assert (tmp_path / "out" / "merge.json").exists()
    assert r["summary_line"].startswith("N 16")


def test_build_merge_joins_by_shape_unless_told_not_to(tmp_path):
    """merge=True joins classes by shape after the angle merges, as `build --merge` does;
    join_shapes=False is the paper's rule, as `--no-join-shapes`: the same K_S as the CLI."""
    base = tmp_path / "grid.obj"
    dome_grid(base)
    joined = voussoir.build(str(base), thickness=0.3, ke=1, kd=2, merge=True)
    paper = voussoir.build(str(base), thickness=0.3, ke=1, kd=2, merge=True, join_shapes=False)
    assert joined["K_S"] == 1 and paper["K_S"] == 3  # measured; both meet Eq. 3
    for r in (joined, paper):
        assert "Eq. 3 satisfied" in r["summary_line"]
    voussoir_bin = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"), "tools", "voussoir")
    if os.path.exists(voussoir_bin):
        for flags, expected in (([], joined), (["--no-join-shapes"], paper)):
            out = subprocess.run([voussoir_bin, "build", "--base-mesh", str(base), "--thickness",
                                  "0.3", "--ke", "1", "--kd", "2", "--merge", *flags, "--quiet",
                                  "--out", str(tmp_path / "cli")],
                                 check=True, capture_output=True, text=True).stdout
            assert out.strip().splitlines()[-1] == expected["summary_line"]


def compas_mesh(corners, name):
    """A box as COMPAS 1.17 mesh data (vertex keys as text, faces of keys)."""
    return {"attributes": {"name": name}, "dva": {"x": 0.0, "y": 0.0, "z": 0.0},
            "dea": {}, "dfa": {},
            "vertex": {str(k): {"x": p[0], "y": p[1], "z": p[2]} for k, p in enumerate(corners)},
            "face": {str(k): f for k, f in enumerate(FACES)}, "facedata": {}, "edgedata": {},
            "max_vertex": 7, "max_face": 5}


def test_compas_assembly_is_read_with_its_supports(tmp_path):
    # As compas_assembly 0.7 writes an Assembly with COMPAS 1.17's json_dump.
    nodes = {str(k): {"block": {"dtype": "compas_assembly.datastructures/Block",
                                "value": compas_mesh(box(0, z0=k), f"stone {k}")},
                      "is_support": k == 0}
             for k in range(2)}
    doc = {"dtype": "compas_assembly.datastructures/Assembly",
           "value": {"attributes": {"name": "tower"},
                     "graph": {"dtype": "compas.datastructures/Graph",
                               "value": {"attributes": {}, "dna": {}, "dea": {}, "node": nodes,
                                         "edge": {"0": {}, "1": {}}, "max_node": 1}}}}
    path = tmp_path / "tower.json"
    path.write_text(json.dumps(doc))
    m = voussoir.evaluate(str(path))
    assert m["element_count"] == 2 and m["contact_count"] == 1
    assert m["element_names"] == ["stone 0", "stone 1"]
    assert m["supports"] == [0]
    assert m["summary"]["G_max"] == 0.0 and m["summary"]["O_max"] == 0.0


def test_a_base_mesh_is_read_with_every_check_the_command_makes(tmp_path):
    """build() and run() read a base mesh as `voussoir build` does: faces folded back onto
    each other are refused, naming the file and the face's line."""
    folded = os.path.join(ROOT, "tests", "bad_inputs", "folded_quads.obj")
    for call in (lambda: voussoir.build(folded, thickness=0.1),
                 lambda: voussoir.run(0.1, base_mesh=folded)):
        with pytest.raises(voussoir.InputError, match=r"folded_quads\.obj:9: base mesh: face 1 "
                                                      r"and face 2 are folded back"):
            call()


def test_build_and_run_write_the_directory_the_command_writes(tmp_path):
    """The same files as `voussoir build --gltf` and `voussoir run --gltf` (report.html
    included for run when the build has three.js), written in one step: no staging
    directory is left beside them."""
    base = tmp_path / "grid.obj"
    dome_grid(base)
    voussoir_bin = os.path.join(ROOT, os.environ.get("BUILD_DIR", "build"), "tools", "voussoir")
    if not os.path.exists(voussoir_bin):
        pytest.skip(f"no voussoir program at {voussoir_bin}")
    voussoir.build(str(base), thickness=0.3, ke=1, kd=2, merge=True, out=str(tmp_path / "py"),
                   gltf=str(tmp_path / "py" / "shell.glb"))
    subprocess.run([voussoir_bin, "build", "--base-mesh", str(base), "--thickness", "0.3",
                    "--ke", "1", "--kd", "2", "--merge", "--quiet", "--out",
                    str(tmp_path / "cli"), "--gltf", str(tmp_path / "cli" / "shell.glb")],
                   check=True, capture_output=True)
    voussoir.run(0.3, base_mesh=str(base), ke=1, kd=2, out=str(tmp_path / "pyrun"))
    subprocess.run([voussoir_bin, "run", "--base-mesh", str(base), "--thickness", "0.3",
                    "--ke", "1", "--kd", "2", "--quiet", "--no-analyze", "--out",
                    str(tmp_path / "clirun")], check=True, capture_output=True)
    for py, cli in (("py", "cli"), ("pyrun", "clirun")):
        files = sorted(p.name for p in (tmp_path / py).iterdir())
        assert files == sorted(p.name for p in (tmp_path / cli).iterdir())
        assert "build.json" in files
    assert "shell.glb" in os.listdir(tmp_path / "py") and "merge.json" in os.listdir(tmp_path / "py")
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".staging")]
