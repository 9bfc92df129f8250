#!/usr/bin/python3
"""Opens a voussoir report.html in headless Chromium (from file://, no network) and saves a
screenshot of its 3-D view; also what the page says about itself (data-* attributes of its
body: ready, errors, the view's rectangle). Used by scripts/pictures and the ctest
ReportBrowser.

    scripts/report_screenshot.py REPORT.html OUT.png [--colour template|error|distance|course]
"""
import argparse
import html
import json
import re
import subprocess
import sys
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


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("report")
    p.add_argument("out")
    p.add_argument("--colour", choices=["template", "error", "distance", "course"],
                   default="template",
                   help="course: by assembly step (a report with an assembly sequence)")
    a = p.parse_args()
    url = "file://" + a.report + ("" if a.colour == "template" else "#" + a.colour)
    state = page_state(url)
    if state.get("errors") != "0" or state.get("ready") != "yes":
        sys.exit(f"{a.report}: the page did not run cleanly: {state}")
    matplotlib.image.imsave(a.out, view_pixels(url, state))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
