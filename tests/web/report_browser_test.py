#!/usr/bin/python3
"""ctest ReportBrowser: `voussoir run` writes report.html; headless Chromium opens it from
file:// and must find no errors (the page counts uncaught errors and console errors and
warnings in data-errors), and its screenshot must show the 3-D view not blank, with at least
min(K_S, palette size) of the template colours. Opened as report.html#course, the view must
show the colour of every assembly step (analysis.json's sequence); as report.html#distance,
the colours of the elements' distances to the surface that a tenth of them or more have. Exit 77
(skipped) without chromium.

    tests/web/report_browser_test.py VOUSSOIR_BINARY
"""
import colorsys
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

# Paul Tol's "muted" palette, as export/gltf.cpp colours templates.
PALETTE = ["#cc6677", "#332288", "#ddcc77", "#117733", "#88ccee", "#882255", "#44aa99",
           "#999933", "#aa4499"]
# viridis in 8 steps, as export/gltf.cpp colours assembly steps (sequential_colour).
VIRIDIS = ["#440154", "#46337e", "#365c8d", "#277f8e", "#1fa187", "#4ac16d", "#9fda3a",
           "#fde725"]


def step_colours(steps):
    """The colours of assembly steps 1..steps (sequential_colour(k, steps))."""
    return sorted({VIRIDIS[0 if steps <= 1 else k * 7 // (steps - 1)] for k in range(steps)})
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "lib"))
from report_screenshot import page_state, view_pixels  # noqa: E402


def hue(hex_colour):
    r, g, b = (int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5))
    return colorsys.rgb_to_hsv(r, g, b)[0] * 360


def colours_seen(pixels, wanted):
    """Which of the wanted palette colours appear (by hue, lit or shaded) on 100+ pixels."""
    rgb = pixels[..., :3].reshape(-1, 3)
    mx, mn = rgb.max(axis=1), rgb.min(axis=1)
    saturated = (mx - mn) > 0.12
    hsv = np.array([colorsys.rgb_to_hsv(*p) for p in rgb[saturated]])
    seen = []
    for c in wanted:
        d = np.abs(((hsv[:, 0] * 360 - hue(c)) + 180) % 360 - 180)
        if np.count_nonzero(d < 6) >= 100:
            seen.append(c)
    return seen, np.count_nonzero(saturated) / len(rgb)


def main():
    if shutil.which("chromium") is None:
        print("SKIP: chromium not found (scripts/setup installs Debian's chromium)")
        return 77
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        subprocess.run([sys.argv[1], "run", "--scale", "2", "--no-merge", "--quiet", "--out", out],
                       check=True)
        with open(os.path.join(out, "build.json")) as f:
            ks = json.load(f)["counts"]["K_S"]
        url = "file://" + os.path.join(out, "report.html")
        state = page_state(url)
        print("body:", state)
        assert state.get("errors") == "0", f"errors on the page: {state.get('last-error')}"
        assert state.get("ready") == "yes", "the viewer did not finish"
        view = view_pixels(url, state)
        wanted = PALETTE[:min(ks, len(PALETTE))]
        seen, coloured = colours_seen(view, wanted)
        print(f"K_S {ks}; template colours seen {len(seen)} of {len(wanted)}: {seen}; "
              f"{100 * coloured:.1f}% of the view coloured")
        assert coloured > 0.03, "the 3-D view is blank"
        assert len(seen) >= len(wanted), f"only {seen} of {wanted} in the view"
        with open(os.path.join(out, "analysis.json")) as f:
            steps = len(json.load(f)["sequence"]["steps"])
        state = page_state(url + "#course")
        assert state.get("errors") == "0", f"errors on the page: {state.get('last-error')}"
        wanted = step_colours(steps)
        seen, _ = colours_seen(view_pixels(url + "#course", state), wanted)
        print(f"{steps} assembly steps; their colours seen {len(seen)} of {len(wanted)}: {seen}")
        assert len(seen) == len(wanted), f"only {seen} of {wanted} in the view by step"
        with open(os.path.join(out, "report.html")) as f:
            html = f.read()
        at = html.index("id='voussoir-data'>") + len("id='voussoir-data'>")
        elements = json.loads(html[at:html.index("</script>", at)])["elements"]
        counts = {}
        for e in elements:
            counts[e["distance_colour"]] = counts.get(e["distance_colour"], 0) + 1
        wanted = sorted(c for c, n in counts.items() if n >= len(elements) / 10)
        state = page_state(url + "#distance")
        assert state.get("errors") == "0", f"errors on the page: {state.get('last-error')}"
        seen, _ = colours_seen(view_pixels(url + "#distance", state), wanted)
        print(f"distance colours of a tenth of the elements or more seen {len(seen)} of "
              f"{len(wanted)}: {seen}")
        assert wanted and len(seen) == len(wanted), f"only {seen} of {wanted} by distance"
    print("report.html: no errors, view drawn")
    return 0


if __name__ == "__main__":
    sys.exit(main())
