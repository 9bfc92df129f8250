#!/usr/bin/python3
"""Scaling of the base-mesh optimisation with the mesh size, from voussoir_optimize_mesh_bench's
Google Benchmark JSON (--benchmark_out).

    scripts/optimize_mesh_bench_table.py optimize_mesh_bench.json [--plot out.png]

Prints a Markdown table, one row per input (faces, vertices, iterations, median seconds, ms per
iteration), sorted by faces, and the slopes of least-squares lines through log(seconds) and
log(iterations) against log(faces): seconds ~ faces^slope. With --plot, also draws both on
log-log axes (matplotlib). Values are the medians over repetitions (the "median" aggregates;
the median of the single runs when there are no aggregates). Benchmarks that were skipped are
listed with their messages. The Blob runs at Table 1's Fig. 16 sizes (counter paper_s) get a
table of their own, against the paper's time, and stay out of the slopes.
"""

import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from merge_bench_table import group_runs  # noqa: E402  (entries by name: median, runs, errors)


def seconds(entry):
    unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[entry.get("time_unit", "ns")]
    return entry["real_time"] * unit


def collect(benchmarks):
    """Per case: faces, vertices, iterations and the median seconds; and the skipped ones."""
    medians, runs, skipped = group_runs(benchmarks)
    rows = []
    for name in sorted(set(runs) | set(medians)):
        if name in medians:
            b = medians[name]
            t = seconds(b)
        else:
            b = runs[name][0]
            t = statistics.median(seconds(r) for r in runs[name])
        rows.append({"case": name.split("/")[-1], "faces": int(b["faces"]),
                     "vertices": int(b["vertices"]), "iterations": int(b["iterations"]),
                     "seconds": t, "paper_s": b.get("paper_s")})
    rows.sort(key=lambda r: r["faces"])
    return rows, skipped


def slope(xs, ys):
    """Least-squares slope of log(y) against log(x)."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.fmean(lx), statistics.fmean(ly)
    sxx = sum((x - mx) ** 2 for x in lx)
    return sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / sxx if sxx > 0 else float("nan")


def table(rows):
    lines = ["| case | faces | vertices | iterations | median s | ms / iteration |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        per = 1e3 * r["seconds"] / r["iterations"] if r["iterations"] else float("nan")
        lines.append(f"| {r['case']} | {r['faces']} | {r['vertices']} | {r['iterations']} | "
                     f"{r['seconds']:.2f} | {per:.2f} |")
    return "\n".join(lines)


def paper_table(rows):
    """The Blob runs at Table 1's Fig. 16 sizes against the paper's optim. mesh time."""
    lines = ["| case | faces | iterations | median s | paper s | ours / paper |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['faces']} | {r['iterations']} | {r['seconds']:.2f} | "
                     f"{r['paper_s']:.2f} | {r['seconds'] / r['paper_s']:.1f} |")
    return "\n".join(lines)


def plot(rows, path, s_time, s_iter):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    faces = [r["faces"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.loglog(faces, [r["seconds"] for r in rows], "o-", label=f"seconds (slope {s_time:.2f})")
    ax.loglog(faces, [r["iterations"] / 1000 for r in rows], "s--",
              label=f"iterations / 1000 (slope {s_iter:.2f})")
    for r in rows:
        ax.annotate(r["case"], (r["faces"], r["seconds"]), textcoords="offset points",
                    xytext=(4, 4), fontsize=7)
    ax.set_xlabel("faces")
    ax.set_title("voussoir optimize-mesh: time and iterations against size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("json")
    parser.add_argument("--plot", help="write a log-log plot (PNG) here")
    args = parser.parse_args()
    with open(args.json, encoding="utf-8") as f:
        rows, skipped = collect(json.load(f).get("benchmarks", []))
    blob_runs = [r for r in rows if r["paper_s"]]
    rows = [r for r in rows if not r["paper_s"]]
    if not rows and not blob_runs:
        print("optimize_mesh_bench_table: no benchmark ran", file=sys.stderr)
        return 1
    if blob_runs:
        print(paper_table(blob_runs) + "\n")
    if not rows:
        return 0
    print(table(rows))
    s_time = s_iter = float("nan")
    if len(rows) >= 2:
        faces = [r["faces"] for r in rows]
        s_time = slope(faces, [r["seconds"] for r in rows])
        s_iter = slope(faces, [max(r["iterations"], 1) for r in rows])
        print(f"\nMeasured slopes, least squares on log-log: seconds ~ faces^{s_time:.2f}, "
              f"iterations ~ faces^{s_iter:.2f} ({len(rows)} inputs, "
              f"{rows[0]['faces']} to {rows[-1]['faces']} faces).")
    for name, message in sorted(skipped.items()):
        print(f"\nskipped {name}: {message}")
    if args.plot:
        plot(rows, args.plot, s_time, s_iter)
        print(f"\nwrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
