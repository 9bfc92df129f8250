#!/usr/bin/python3
"""ctest StudioApi: `voussoir studio` over HTTP. The options; the preview of the demo's
placement, and a changed scale changing it; bad requests (an unknown tiling, a bad upload, an
oversized body, paths that try to leave the workdir) answered with a JSON error while the server
keeps serving; a run of the demo with its progress streamed as server-sent events, its report,
glTF and run.json served, the 3-D view's data of a run; bad merge options refused and a
fixed template count reaching the merge; a queued run cancelled, a running one cancelled, and a failing run
recorded as failed.

    tests/web/studio_api_test.py VOUSSOIR_BINARY
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
import zipfile
import io

DEMO = {"surface": {"kind": "dome", "parameters": {}}, "tiling": {"name": "4^4"}, "scale": 1.2,
        "rotation": 0, "offset": [0, 0]}


class Studio:
    def __init__(self, binary, workdir):
        self.proc = subprocess.Popen([binary, "studio", "--port", "0", "--workdir", workdir,
                                      "--max-upload-mb", "1"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert m, f"the studio did not say where it listens: {line!r}"
        self.base = f"http://127.0.0.1:{m.group(1)}"

    def request(self, path, body=None, method=None):
        data = None if body is None else (body if isinstance(body, bytes) else json.dumps(body).encode())
        req = urllib.request.Request(self.base + path, data=data, method=method)
        try:
            with urllib.request.urlopen(req, timeout=600) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def json(self, path, body=None, expect=200):
        status, raw = self.request(path, body)
        assert status == expect, f"{path}: HTTP {status}, expected {expect}: {raw[:300]!r}"
        return json.loads(raw)

    def events(self, run):
        """The progress events of a run and its end state, from the event stream."""
        events, end = [], None
        with urllib.request.urlopen(self.base + f"/api/runs/{run}/events", timeout=600) as r:
            kind = "message"
            for raw in r:
                line = raw.decode().rstrip("\n")
                if line.startswith("event: "):
                    kind = line[7:]
                elif line.startswith("data: "):
                    (events.append if kind == "message" else lambda d: None)(json.loads(line[6:]))
                    if kind == "end":
                        end = json.loads(line[6:])
                        break
        return events, end

    def stop(self):
        self.proc.terminate()
        self.proc.wait(timeout=30)


def error_of(studio, path, body, status):
    got, raw = studio.request(path, body)
    assert got == status, f"{path}: HTTP {got}, expected {status}: {raw[:200]!r}"
    message = json.loads(raw)["error"]
    assert message, f"{path}: an empty error"
    return message


def main():
    binary = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        workdir = os.path.join(tmp, "studio")
        studio = Studio(binary, workdir)
        try:
            check(studio, workdir, tmp)
        finally:
            studio.stop()
        studio = Studio(binary, workdir)
        try:
            check_restart(studio)
        finally:
            studio.stop()
    print("studio API: all checks passed")


def check(studio, workdir, tmp):
    options = studio.json("/api/options")
    assert len(options["tilings"]) == 11 and "dome" in [s["name"] for s in options["surfaces"]]

    # The preview of the demo's placement, then at another scale.
    t = time.monotonic()
    p = studio.json("/api/preview", DEMO)
    first = time.monotonic() - t
    assert p["kept"] > 0 and len(p["base_mesh"]["faces"]) == p["kept"]
    assert 0 <= p["uncovered_fraction"] < 0.05, p["uncovered_fraction"]
    t = time.monotonic()
    q = studio.json("/api/preview", dict(DEMO, scale=2.0))
    again = time.monotonic() - t
    assert 0 < q["kept"] < p["kept"], (q["kept"], p["kept"])
    print(f"preview: {1000 * first:.0f} ms (parameterizing), {1000 * again:.0f} ms after a change")

    # Bad requests: a JSON error each, and the server goes on.
    assert "5^5" in error_of(studio, "/api/preview", dict(DEMO, tiling={"name": "5^5"}), 400)
    error_of(studio, "/api/preview", b"{not json", 400)
    error_of(studio, "/api/preview", dict(DEMO, scale=-1), 400)
    error_of(studio, "/api/upload?kind=surface&name=bad.obj", b"v 0 0\nf 1 2 3\n", 400)
    error_of(studio, "/api/upload?kind=surface&name=../escape.obj", b"v 0 0 0\n", 400)
    assert not os.path.exists(os.path.join(tmp, "escape.obj"))
    error_of(studio, "/api/upload?kind=surface&name=big.obj", b"#" * (2 << 20), 413)
    for path in ("/runs/1/../../../etc/passwd", "/runs/1/%2e%2e/%2e%2e/etc/passwd",
                 "/runs/1/a/b/c"):
        got, _ = studio.request(path)
        assert got in (400, 404), f"{path}: HTTP {got}"
    quad = "".join(f"v {x} {y} {0.1 * (x * x + y * y)}\n" for y in range(4) for x in range(4))
    quad += "".join(f"f {j * 4 + i + 1} {j * 4 + i + 2} {j * 4 + i + 6} {j * 4 + i + 5}\n"
                    for j in range(3) for i in range(3))
    up = studio.json("/api/upload?kind=surface&name=quads.obj", quad.encode())
    assert up["upload"] == "quads.obj" and up["faces"] == 18  # triangulated on reading
    assert studio.json("/api/options")["tilings"] == options["tilings"]
    off = "OFF\n16 9 0\n" + quad.replace("v ", "").split("f ")[0] + "".join(
        f"4 {j * 4 + i} {j * 4 + i + 1} {j * 4 + i + 5} {j * 4 + i + 4}\n" for j in range(3) for i in range(3))
    assert studio.json("/api/upload?kind=surface&name=quads.off", off.encode())["faces"] == 18
    assert studio.json("/api/upload?kind=base-mesh&name=grid.obj", quad.encode())["faces"] == 9
    error_of(studio, "/api/upload?kind=base-mesh&name=folded.obj",
             open(os.path.join(os.path.dirname(__file__), "..", "bad_inputs", "folded_quads.obj"),
                  "rb").read(), 400)
    assert not os.path.exists(os.path.join(workdir, "uploads", "folded.obj"))
    given = studio.json("/api/preview", {"surface": {"base_mesh": "grid.obj"}})
    assert given["given_base_mesh"] and given["kept"] == 9

    # A run of the demo, its progress streamed, its files served.
    run = studio.json("/api/runs", dict(DEMO, thickness=0.5, ke=1, kd=1), expect=201)["id"]
    events, end = studio.events(run)
    assert end["status"] == "done", end
    assert any(e["stage"] == "remesh" for e in events) and len(events) > 3, events[:5]
    assert end["summary"].startswith("N ")
    for name, kind in (("report.html", b"<!doctype html"), ("run.json", b"{"),
                       ("shell.glb", b"glTF")):
        got, raw = studio.request(f"/runs/{run}/{name}")
        assert got == 200 and raw[:20].lower().startswith(kind.lower()), (name, got, raw[:20])

    # Cancelling: a long run is cancelled while it runs, one queued behind it at once.
    slow = dict(DEMO, scale=0.6, thickness=0.5)
    running = studio.json("/api/runs", slow, expect=201)["id"]
    queued = studio.json("/api/runs", slow, expect=201)["id"]
    assert studio.json(f"/api/runs/{queued}/cancel", {})["cancelled"]
    assert studio.json(f"/api/runs/{queued}")["status"] == "cancelled"
    while studio.json(f"/api/runs/{running}")["status"] == "queued":
        time.sleep(0.05)
    assert studio.json(f"/api/runs/{running}/cancel", {})["cancelled"]
    _, end = studio.events(running)
    assert end["status"] == "cancelled", end

    # A run that fails is recorded, and the server still serves.
    failing = studio.json("/api/runs", dict(DEMO, scale=1e-4, thickness=0.5), expect=201)["id"]
    _, end = studio.events(failing)
    assert end["status"] == "failed" and end["error"], end
    statuses = [r["status"] for r in studio.json("/api/runs")]
    assert statuses == ["done", "cancelled", "cancelled", "failed"], statuses
    assert studio.json("/api/preview", DEMO)["kept"] == p["kept"]
    row = studio.json("/api/runs")[0]["row"]
    assert row["result"]["N"] == 188 and row["result"]["eq3"], row
    assert "stands" in row["equilibrium"], row
    got, sheet = studio.request(f"/runs/{run}/fabrication/fabrication_sheet.md")
    assert got == 200 and sheet, got
    got, stl = studio.request(f"/runs/{run}/fabrication/templates/template_001.stl")
    assert got == 200 and len(stl) > 84, got
    got, raw = studio.request(f"/api/runs/{run}/zip")
    names = zipfile.ZipFile(io.BytesIO(raw)).namelist()
    assert got == 200 and "run-0001/run.json" in names and "run-0001/report.html" in names, names
    assert studio.request(f"/api/runs/{failing}/zip")[0] == 404
    # The data the page's 3-D view draws: every element with a colour per colouring.
    view = studio.json(f"/api/runs/{run}/view")
    assert len(view["elements"]) == 188 and len(view["templates"]) == row["result"]["K_S"], view.keys()
    for key in ("template_colour", "error_colour", "distance_colour"):
        assert all(e[key].startswith("#") for e in view["elements"]), key
    # Every colouring offered, as the report offers them, has a colour on every element.
    offered = [key for key, _ in view["colourings"]]
    assert offered[:3] == ["template", "error", "distance"], offered
    for key in offered:
        assert all(f"{key}_colour" in e for e in view["elements"]), key
    assert studio.request(f"/api/runs/{failing}/view")[0] == 404
    # Merge options: bad values refused, good ones reach the merge.
    for bad in ({"modify_candidates": -1}, {"target_templates": 1.5}, {"fixed_boundary": "yes"}):
        error_of(studio, "/api/runs", dict(DEMO, thickness=0.5, **bad), 400)
    # A run from an uploaded base mesh (remeshing skipped), with exactly two templates.
    given_run = studio.json("/api/runs", {"surface": {"base_mesh": "grid.obj"}, "thickness": 0.3,
                                          "ke": 1, "kd": 1, "target_templates": 2,
                                          "fixed_boundary": True}, expect=201)["id"]
    _, end = studio.events(given_run)
    assert end["status"] == "done" and end["summary"].startswith("N 9 "), end
    given_row = studio.json(f"/api/runs")[-1]["row"]["result"]
    assert given_row["K_S"] == 2, given_row


def check_restart(studio):
    """A studio started again on the same workdir lists the earlier runs and numbers new ones
    after them (no run directory is written over)."""
    runs = studio.json("/api/runs")
    assert [r["id"] for r in runs] == [1, 2, 3, 4, 5], runs
    assert runs[0]["status"] == "done" and runs[0]["row"]["result"]["N"] == 188, runs[0]
    assert all(r["status"] == "stopped" for r in runs[1:4]) and runs[4]["status"] == "done", runs
    assert studio.json("/api/runs", dict(DEMO, scale=1e-4, thickness=0.5), expect=201)["id"] == 6


if __name__ == "__main__":
    main()
