#!/usr/bin/python3
"""Markdown tables from voussoir_merge_bench's Google Benchmark JSON (--benchmark_out).

    scripts/merge_bench_table.py merge_bench.json

Reads the benchmarks merge/<case>/<variant>/<tolerance> (variant mn10 = the paper's
m = n = 10, exhaustive = m = n = 0; tolerance tol_inf = polygon clusters by edge-ID sequence
like the authors' K_F, tol_0.05 = voussoir's default) and prints, per tolerance, one row per
case: N, K_F (ours / theirs), K_S before the merge, ours after (m = n = 10 and exhaustive), the
authors' K_S on the same input (upstream-run) and Table 1's, Eq. 3 after the merge, our median
merge seconds, theirs (opt_cutting_plane), the speedup theirs / ours, Table 1's
optim_angle_min and the speedup against it. Values are the medians over repetitions (the
"median" aggregates; the median of the single runs when there are no aggregates). Then the
work per benchmark (wall-clock and CPU seconds, trials, accepted, contacts evaluated), merge_large/Blob10k if it ran, and the
benchmarks that were skipped with their messages. Standard library only.
"""

import json
import statistics
import sys
from collections import OrderedDict

VARIANTS = ("mn10", "exhaustive")
TOLERANCES = (
    ("tol_inf", "polygon tolerance ∞ (K_F = edge-ID groups, like the authors')"),
    ("tol_0.05", "polygon tolerance 0.05 (voussoir's default)"),
)


def base_name(entry):
    """The benchmark's name without the parts Google Benchmark appends (/manual_time,
    /iterations:1, /repeats:1, ...)."""
    name = entry.get("run_name") or entry["name"]
    parts = [p for p in name.split("/")
             if p not in ("manual_time", "real_time", "process_time")
             and p.split(":")[0] not in ("iterations", "repeats", "min_time", "threads")]
    return "/".join(parts)


def group_runs(benchmarks):
    """Google Benchmark entries by run name: the median aggregate (when repeated), the single
    runs in their order, and the error message of each failed run."""
    medians, singles, errors = {}, OrderedDict(), OrderedDict()
    for b in benchmarks:
        name = base_name(b)
        if b.get("error_occurred"):
            errors[name] = b.get("error_message", "")
        elif b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = b
        else:
            singles.setdefault(name, []).append(b)
    return medians, singles, errors


def collect(benchmarks):
    """run name -> (counters of the median, or None) and run name -> error message."""
    medians, singles, errors = group_runs(benchmarks)
    out = OrderedDict()
    for name in list(singles) + [n for n in medians if n not in singles]:
        if name in medians:
            out[name] = medians[name]
        else:
            runs = singles[name]
            keys = set.intersection(*(set(k for k, v in r.items() if isinstance(v, (int, float))) for r in runs))
            out[name] = {k: statistics.median(r[k] for r in runs) for k in keys}
    return out, errors


def num(d, key):
    v = d.get(key) if d else None
    return v if isinstance(v, (int, float)) else None


def fmt_int(v):
    return "–" if v is None else str(int(round(v)))


def fmt_s(v):
    if v is None:
        return "–"
    if v >= 100:
        return f"{v:.0f}"
    if v >= 10:
        return f"{v:.1f}"
    if v >= 0.01:
        return f"{v:.3f}" if v < 1 else f"{v:.2f}"
    return f"{v:.2g}"


def fmt_x(v):
    if v is None:
        return "–"
    if v >= 100:
        return f"{v:.0f}×"
    if v >= 10:
        return f"{v:.1f}×"
    if v >= 1:
        return f"{v:.2f}×"
    return f"{v:.2g}×"


def fmt_eq3(v):
    return "–" if v is None else ("yes" if v >= 0.5 else "**no**")


def row(cells):
    return "| " + " | ".join(cells) + " |"


def merge_table(runs, tol, title):
    cases = OrderedDict()
    for name, counters in runs.items():
        parts = name.split("/")
        if len(parts) == 4 and parts[0] == "merge" and parts[3] == tol and parts[2] in VARIANTS:
            cases.setdefault(parts[1], {})[parts[2]] = counters
    if not cases:
        return []
    lines = [
        f"**{title}**",
        "",
        row(["case", "N", "K_F ours / theirs", "K_S before", "ours after m=n=10", "ours after exhaustive",
             "theirs", "Table 1 K_S", "Eq. 3 (m=n=10 / exh.)", "ours s m=n=10", "ours s exh.", "their s",
             "speedup", "Table 1 min", "speedup vs Table 1"]),
        row(["---"] + ["---:"] * 14),
    ]
    for case, v in cases.items():
        p, e = v.get("mn10"), v.get("exhaustive")
        any_ = p or e
        lines.append(row([
            case,
            fmt_int(num(any_, "N")),
            f"{fmt_int(num(any_, 'KF'))} / {fmt_int(num(any_, 'KF_theirs'))}",
            fmt_int(num(any_, "KS_before")),
            fmt_int(num(p, "KS_after")),
            fmt_int(num(e, "KS_after")),
            fmt_int(num(any_, "KS_theirs")),
            fmt_int(num(any_, "KS_table1")),
            f"{fmt_eq3(num(p, 'eq3_after'))} / {fmt_eq3(num(e, 'eq3_after'))}",
            fmt_s(num(p, "merge_s")),
            fmt_s(num(e, "merge_s")),
            fmt_s(num(any_, "theirs_s")),
            fmt_x(num(p, "speedup")),
            fmt_s(num(any_, "table1_min")),
            fmt_x(num(p, "speedup_table1")),
        ]))
    lines.append("")
    return lines


def work_table(runs):
    lines = [
        "**Merge work** (median wall-clock seconds and CPU seconds of the calling thread -- less "
        "sensitive to other load; trials, accepted merges, contacts evaluated)",
        "",
        row(["benchmark", "wall s", "thread CPU s", "trials", "accepted", "contacts evaluated", "K_S before → after",
             "Eq. 3 before → after"]),
        row(["---", "---:", "---:", "---:", "---:", "---:", "---:", "---:"]),
    ]
    n = 0
    for name, c in runs.items():
        if not name.startswith("merge/"):
            continue
        n += 1
        lines.append(row([
            name[len("merge/"):],
            fmt_s(num(c, "merge_s")),
            fmt_s(num(c, "merge_cpu_s")),
            fmt_int(num(c, "trials")),
            fmt_int(num(c, "accepted")),
            fmt_int(num(c, "contacts_evaluated")),
            f"{fmt_int(num(c, 'KS_before'))} → {fmt_int(num(c, 'KS_after'))}",
            f"{fmt_eq3(num(c, 'eq3_before'))} → {fmt_eq3(num(c, 'eq3_after'))}",
        ]))
    lines.append("")
    return lines if n else []


def large_table(runs):
    lines = []
    for name, c in runs.items():
        if not name.startswith("merge_large/"):
            continue
        if not lines:
            lines = [
                "**Large input** (raw remeshed mesh, not optimized; one run)",
                "",
                row(["benchmark", "N", "K_F", "K_S before → after", "Eq. 3 before → after", "build s",
                     "merge s", "total s", "build / merge thread CPU s", "trials", "accepted", "contacts evaluated"]),
                row(["---"] + ["---:"] * 11),
            ]
        lines.append(row([
            name[len("merge_large/"):],
            fmt_int(num(c, "N")),
            fmt_int(num(c, "KF")),
            f"{fmt_int(num(c, 'KS_before'))} → {fmt_int(num(c, 'KS_after'))}",
            f"{fmt_eq3(num(c, 'eq3_before'))} → {fmt_eq3(num(c, 'eq3_after'))}",
            fmt_s(num(c, "build_s")),
            fmt_s(num(c, "merge_s")),
            fmt_s(num(c, "total_s")),
            f"{fmt_s(num(c, 'build_cpu_s'))} / {fmt_s(num(c, 'merge_cpu_s'))}",
            fmt_int(num(c, "trials")),
            fmt_int(num(c, "accepted")),
            fmt_int(num(c, "contacts_evaluated")),
        ]))
    return lines + [""] if lines else []


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 2 if len(argv) != 2 else 0
    try:
        with open(argv[1], encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        print(f"merge_bench_table: cannot read {argv[1]}: {e}", file=sys.stderr)
        return 1
    runs, errors = collect(data.get("benchmarks", []))
    ctx = data.get("context", {})
    reps = {b.get("repetitions") for b in data.get("benchmarks", [])
            if "repetitions" in b and base_name(b).startswith("merge/")}
    lines = []
    for tol, title in TOLERANCES:
        lines += merge_table(runs, tol, title)
    if any(line.startswith("**polygon") for line in lines):
        lines += [
            (f"Medians of {max(reps)} repetitions" if reps and max(reps) > 1 else "One repetition") +
            f" on {ctx.get('num_cpus', '?')} CPUs (load average at start: "
            + ", ".join(f"{x:.2f}" for x in ctx.get("load_avg", [])) + "). "
            "Our seconds: wall-clock time of merge_clusters alone (build excluded). Their seconds: "
            "time_wall_s.opt_cutting_plane of their code on the same input (upstream-run). "
            "Speedups are for m = n = 10: their seconds / ours, Table 1 minutes × 60 / ours. "
            "Table 1's K_S and minutes are for the authors' own optimized mesh of the same input.",
            "",
        ]
    lines += work_table(runs)
    lines += large_table(runs)
    if errors:
        lines.append("**Skipped**")
        lines.append("")
        lines += [f"- {name}: {msg}" for name, msg in errors.items()]
        lines.append("")
    if not lines:
        print("merge_bench_table: no merge benchmarks in " + argv[1], file=sys.stderr)
        return 1
    print("\n".join(lines).rstrip())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
