#!/usr/bin/env python3
"""The two runs of issue 19 that used to stop: `voussoir run --exhaustive` with the outer loop
on a dome under a rhombus (diamond) tiling and under a pentagon-snow tiling, thickness 0.04.

    outer_loop_long_test.py VOUSSOIR

The dome is `voussoir surface dome` (radius 10, 60° cap), tiled for N near 373 and 228; the rhombus tiling is a 60° rhombus cell made
here and repeated (`--repeat`), so that case needs nothing from outside; the pentagon-snow
case uses the authors' TilePattern/Pattern2D_Pentagon_Snow.obj and is left out without
VOUSSOIR_DATA_DIR. Each run must exit 0 with a result in run.json. Attempts of the outer loop
that cannot be built are printed: they are recorded and skipped, and the loop goes on.
Several minutes: label long. Exits 0 on success, 1 on a failure.
"""
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

RHOMBUS = "v 0 0 0\nv 1 0 0\nv 1.5 0.8660254037844386 0\nv 0.5 0.8660254037844386 0\nf 1 2 3 4\n"


def run(voussoir, surface, tiling_args, out):
    cmd = [voussoir, "run", "--surface", str(surface), *tiling_args, "--thickness", "0.04",
           "--exhaustive", "--quiet", "--no-report", "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return f"{' '.join(cmd)}: exit {done.returncode}: {done.stderr.strip()}"
    j = json.loads((out / "run.json").read_text())
    failed = [a for a in j["attempts"] if "failure" in a]
    r = j["result"]
    print(f"{out.name}: N {r['N']}, K_S {r['K_S']}, Eq. 3 {r['eq3']}, result attempt "
          f"{j['result_attempt']} of {len(j['attempts'])}; {len(failed)} skipped")
    for a in failed:
        print(f"  K_E {a['K_E']} K_D {a['K_D']}: {a['failure']}")
    return ""


def main():
    voussoir = sys.argv[1]
    # The authors' data: $VOUSSOIR_DATA_DIR, else data/upstream from scripts/get-data.
    fetched = Path(__file__).resolve().parents[2] / "data" / "upstream"
    data = os.environ.get("VOUSSOIR_DATA_DIR") or (str(fetched) if fetched.is_dir() else "")
    failures = []
    with tempfile.TemporaryDirectory(prefix="voussoir_outer_loop_") as tmp:
        tmp = Path(tmp)
        dome = tmp / "dome.obj"
        subprocess.run([voussoir, "surface", "dome", "-o", str(dome)],
                       check=True, capture_output=True)
        cell = tmp / "rhombus.obj"
        cell.write_text(RHOMBUS)
        failures.append(run(voussoir, dome, ["--tiling-file", str(cell), "--repeat",
                                             "1,0,0.5,0.8660254037844386", "--scale", "0.924"],
                            tmp / "rhombus"))
        snow = Path(data) / "TilePattern" / "Pattern2D_Pentagon_Snow.obj"
        if data and snow.is_file():
            failures.append(run(voussoir, dome, ["--tiling-file", str(snow), "--scale", "2.9"],
                                tmp / "pentagon-snow"))
        else:
            print("pentagon-snow: skipped (the authors' data is absent: run scripts/get-data or "
                  "set VOUSSOIR_DATA_DIR)")
    failures = [f for f in failures if f]
    for f in failures:
        print("FAILED: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
