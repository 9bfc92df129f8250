#!/usr/bin/env python3
"""Kills `voussoir run` with SIGKILL at random moments and checks that its output directory
then holds either the previous complete result or the new complete one, never a mix.

    crash_safe_test.py VOUSSOIR COMPARE_OUTPUTS [--kills N] [--seed S]

Result A (thickness 0.5) is written first; each trial restores it, starts run B (thickness
0.45, same directory) and kills it: half of the kills at a uniformly random moment of B's
run, half after B starts writing (its staging directory appears, or the directory's entries
change), at a random delay within the writing time. The directory is then compared (scripts/compare-outputs:
times aside) with A and with B run to completion over A; it must equal one of them. Finally
B runs to completion after a kill and must give B. Exits 0 on success, 1 on a failure.
"""
import argparse
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run_args(voussoir, surface, out, thickness):
    return [voussoir, "run", "--surface", str(surface), "--tiling", "4^4", "--scale", "2",
            "--thickness", str(thickness), "--ke", "1", "--kd", "1", "--quiet",
            "--out", str(out), "--gltf", str(out / "shell.glb")]


def complete(args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"crash_safe_test: {' '.join(args)} failed:\n{done.stderr}")


def same(compare, a, b):
    return subprocess.run([compare, str(a), str(b)], capture_output=True).returncode == 0


def restore(reference, out):
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(reference, out, symlinks=True)


def writing_started(out, staging, mtime):
    """True once the run writes: its staging directory exists, or (for a writer that writes
    in place) the output directory's entries changed."""
    return staging.exists() or out.stat().st_mtime_ns != mtime


def kill_at(args, out, staging, delay, after_writing_starts):
    """Starts args, kills it `delay` s after it starts (or after it starts writing)."""
    mtime = out.stat().st_mtime_ns
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    start = time.monotonic()
    if after_writing_starts:
        while not writing_started(out, staging, mtime) and p.poll() is None:
            time.sleep(0.0005)
        start = time.monotonic()
    while time.monotonic() - start < delay and p.poll() is None:
        time.sleep(0.0005)
    finished = p.poll() is not None
    if not finished:
        p.send_signal(signal.SIGKILL)
    p.wait()
    return finished


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("voussoir")
    ap.add_argument("compare")
    ap.add_argument("--kills", type=int, default=24)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    with tempfile.TemporaryDirectory(prefix="voussoir_crash_safe_") as tmp:
        tmp = Path(tmp)
        surface = tmp / "dome.obj"
        subprocess.run([a.voussoir, "surface", "dome", "--resolution", "12", "-o", str(surface)],
                       check=True, capture_output=True)
        out, staging = tmp / "out", tmp / ".out.staging"
        ref_a, ref_b = tmp / "ref_a", tmp / "ref_b"
        complete(run_args(a.voussoir, surface, out, 0.5))
        shutil.copytree(out, ref_a, symlinks=True)
        t0 = time.monotonic()
        complete(run_args(a.voussoir, surface, out, 0.45))
        run_seconds = time.monotonic() - t0
        shutil.copytree(out, ref_b, symlinks=True)
        if same(a.compare, ref_a, ref_b):
            sys.exit("crash_safe_test: results A and B do not differ; the test would see nothing")
        # How long B spends writing: from its staging directory's appearance to its exit.
        restore(ref_a, out)
        mtime = out.stat().st_mtime_ns
        p = subprocess.Popen(run_args(a.voussoir, surface, out, 0.45), stdout=subprocess.DEVNULL)
        while not writing_started(out, staging, mtime) and p.poll() is None:
            time.sleep(0.0005)
        t1 = time.monotonic()
        p.wait()
        writing_seconds = max(time.monotonic() - t1, 0.001)

        outcomes = {"previous": 0, "new": 0}
        failures = []
        for k in range(a.kills):
            restore(ref_a, out)
            after_staging = k % 2 == 1
            delay = rng.uniform(0, writing_seconds if after_staging else run_seconds)
            kill_at(run_args(a.voussoir, surface, out, 0.45), out, staging, delay, after_staging)
            if same(a.compare, ref_a, out):
                outcomes["previous"] += 1
            elif same(a.compare, ref_b, out):
                outcomes["new"] += 1
            else:
                failures.append(f"kill {k + 1} ({'writing' if after_staging else 'anywhere'}, "
                                f"{delay:.4f} s): the directory is neither result")
                shutil.copytree(out, tmp / f"mixed_{k + 1}", symlinks=True)
        # A run after a kill completes and gives the new result.
        complete(run_args(a.voussoir, surface, out, 0.45))
        if not same(a.compare, ref_b, out):
            failures.append("the run after the kills does not give the new result")
        if staging.exists():
            failures.append("the run after the kills left its staging directory")
        print(f"crash_safe_test: {a.kills} kills (run {run_seconds:.2f} s, writing "
              f"{writing_seconds * 1000:.0f} ms): {outcomes['previous']} left the previous "
              f"result, {outcomes['new']} the new one; {len(failures)} failures")
        for f in failures:
            print("  " + f)
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
