"""A voussoir report.html in headless Chromium (from file://, no network): what the page says
about itself (data-* attributes of its body: ready, errors, the view's rectangle) and the
pixels of its 3-D view. Used by scripts/report-screenshot, scripts/fig12 and the ctest
ReportBrowser.
"""
import html
import json
import re
import subprocess
import tempfile

import matplotlib.image

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-unsafe-swiftshader", "--window-size=1280,1400", "--virtual-time-budget=10000"]


def chromium(url, *args):
    """Runs headless Chromium on the URL with a fresh profile; returns the finished process."""
    with tempfile.TemporaryDirectory() as profile:
        done = subprocess.run(["chromium", *FLAGS, f"--user-data-dir={profile}", *args, url],
                              capture_output=True, text=True, timeout=180)
    if done.returncode != 0:
        raise RuntimeError(f"chromium failed ({done.returncode}): {done.stderr[-2000:]}")
    return done


def page_state(url):
    """The report's body data-* attributes after it ran (ready, errors, last-error, canvas)."""
    dom = chromium(url, "--dump-dom").stdout
    body = re.search(r"<body([^>]*)>", dom).group(1)
    return {k: html.unescape(v) for k, v in re.findall(r'data-([a-z-]+)="([^"]*)"', body)}


def view_pixels(url, state):
    """RGBA pixels (floats in [0, 1]) of the 3-D view, inside its border."""
    with tempfile.TemporaryDirectory() as tmp:
        shot = f"{tmp}/shot.png"
        chromium(url, f"--screenshot={shot}")
        image = matplotlib.image.imread(shot)
    r = json.loads(state["canvas"])
    x0, y0 = int(r["left"]) + 2, int(r["top"]) + 2
    return image[y0:y0 + int(r["height"]) - 4, x0:x0 + int(r["width"]) - 4]
