"""The aggregate of a study: every run's Table 1-shaped row, the Pareto front, plots, index.html.

    study_aggregate.write(study, out_dir)        (the Snakefile's rule aggregate; scripts/study
                                                  after a study that stopped early)

Reads, for every run of the study (sorted by id), records/ID.json (done or failed; "missing"
when the run has not finished) and runs/ID/run.json and merge.json, and writes into out_dir:

  study.csv        one line per run: id, its axes, status and error, N, K_E, K_D, K_F, K_S,
                   K_S of the paper's rule, N/K_S, the six errors and Eq. 3 (rigorous, of the
                   final M'), those of the paper's rule (the merge before its first join), the
                   optimized mesh's distance to the surface and planarity (h), and, when the
                   run analysed it, whether M' stands, its geometric safety factor and load
                   factor; `pareto` marks the front
  study.json       the same rows, the front's objectives and ids, the runs left out
  pareto.csv       the front alone: the runs that completed with Eq. 3, none of which another
                   such run beats (no more templates K_S and no larger C_max, G_max, O_max, one
                   of them smaller)
  study_times.csv  id, status, seconds, peak memory (MiB) against the memory asked, threads:
                   what depends on the machine, apart from the results
  plots/pareto.png K_S against C_max, G_max and O_max; plots/reuse.png N/K_S against N
  index.html       the front and every run, each linking its report.html and log

Results only, in run order, numbers in their shortest exact form: the files are the same bit
for bit whatever ran them, in whatever order, on however many threads. The PNGs are written
without metadata, but the determinism check leaves them out (their pixels come from the
machine's libm and font rendering, not from voussoir).
"""

import csv
import html
import io
import json
import os
import sys
import urllib.parse

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "lib"))
import run_json  # noqa: E402
from voussoir_scripts import write_text_atomically  # noqa: E402

AXES = ("surface", "tiling", "scale", "edge", "rotate", "offset", "thickness", "clusters",
        "merge")
ERRORS = ("C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max")
OBJECTIVES = ("K_S", "C_max_deg", "G_max", "O_max")
RESULT = ("N", "K_E", "K_D", "K_F", "K_S", "K_S_paper_rule", "N_over_K_S", *ERRORS, "eq3",
          *(f"paper_rule_{e}" for e in ERRORS), "paper_rule_eq3", *run_json.KEYS,
          "close_to_surface", "stands", "geometric_safety_factor", "load_factor")
COLUMNS = ("id", *AXES, "status", "exit_code", "error", *RESULT, "pareto", "report")


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def results(run_dir):
    """The result columns of a completed run's directory."""
    run = read_json(os.path.join(run_dir, "run.json")) or {}
    res = run.get("result", {})
    row = {k: res.get(k) for k in ("N", "K_E", "K_D", "K_F", "K_S", "N_over_K_S", *ERRORS, "eq3")}
    merge = read_json(os.path.join(run_dir, "merge.json"))
    paper = merge.get("before_joins") if merge else None
    if merge and paper is None and not merge.get("parameters", {}).get("join_by_shape", True):
        paper = res  # the paper's rule was the whole merge
    if paper:
        row["K_S_paper_rule"] = paper.get("K_S")
        row.update({f"paper_rule_{e}": paper.get(e) for e in (*ERRORS, "eq3")})
    row.update(run_json.fidelity(run))
    attempts = run.get("attempts", [])
    k = run.get("result_attempt", 0)
    if 0 < k <= len(attempts):
        row["close_to_surface"] = attempts[k - 1].get("close_to_surface")
    eq = run.get("equilibrium") or {}
    if "stands" in eq:
        row.update({k: eq.get(k) for k in ("stands", "geometric_safety_factor", "load_factor")})
    build = read_json(os.path.join(run_dir, "build.json")) or {}
    row["thresholds"] = build.get("metrics", {}).get("thresholds", {})  # for the plots' lines
    return row


def rows_of(study, out):
    """Every run's row, in id order, and the times of those that finished."""
    rows, times = [], []
    for run in study.runs:
        row = {"id": run.id, **{k: run.axes.get(k) for k in AXES}}
        record = read_json(os.path.join(out, "records", f"{run.id}.json"))
        if record is None:
            row["status"] = "missing"
        else:
            row.update({k: record.get(k) for k in ("status", "exit_code", "error")})
            times.append({"id": run.id, "status": record.get("status"),
                          "seconds": record.get("seconds"), "max_rss_mb": record.get("max_rss_mb"),
                          "mem_mb_asked": run.mem_mb, "threads": record.get("threads")})
        if row["status"] == "done":
            row.update(results(os.path.join(out, "runs", run.id)))
            report = os.path.join("runs", run.id, "report.html")
            row["report"] = report if os.path.isfile(os.path.join(out, report)) else None
        rows.append(row)
    return rows, times


def dominates(a, b):
    return (all(a[k] <= b[k] for k in OBJECTIVES)
            and any(a[k] < b[k] for k in OBJECTIVES))


def pareto_front(rows):
    """Ids of the completed runs with Eq. 3 that no other such run dominates."""
    valid = [r for r in rows if r["status"] == "done" and r.get("eq3")
             and all(r.get(k) is not None for k in OBJECTIVES)]
    return [r["id"] for r in valid if not any(dominates(o, r) for o in valid)]


def cell(value):
    """A CSV cell: empty for None, 1/0 for booleans, numbers in their shortest exact form."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def csv_text(rows, columns):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([cell(r.get(c)) for c in columns])
    return out.getvalue()


def write(study, out, partial=False):
    """Writes the aggregate files into out; returns (done, failed, missing) counts."""
    rows, times = rows_of(study, out)
    front = set(pareto_front(rows))
    for r in rows:
        r["pareto"] = r["id"] in front
    write_text_atomically(os.path.join(out, "study.csv"), csv_text(rows, COLUMNS))
    write_text_atomically(os.path.join(out, "pareto.csv"),
               csv_text([r for r in rows if r["pareto"]], COLUMNS))
    summary = {"study": study.name, "description": study.description,
               "pareto_front": {"objectives": list(OBJECTIVES),
                                "among": "completed runs with Eq. 3",
                                "ids": [r["id"] for r in rows if r["pareto"]]},
               "left_out": study.dropped, "partial": partial,
               "runs": [{c: r.get(c) for c in COLUMNS} for r in rows]}
    write_text_atomically(os.path.join(out, "study.json"), json.dumps(summary, indent=1) + "\n")
    write_text_atomically(os.path.join(out, "study_times.csv"),
               csv_text(times, ("id", "status", "seconds", "max_rss_mb", "mem_mb_asked",
                                "threads")))
    plots = write_plots(rows, os.path.join(out, "plots"))
    write_text_atomically(os.path.join(out, "index.html"), index_html(study, rows, plots, partial))
    counts = [sum(r["status"] == s for r in rows) for s in ("done", "failed", "missing")]
    return tuple(counts)


def write_plots(rows, folder):
    """plots/pareto.png and plots/reuse.png (relative names), or [] without matplotlib."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    number = {r["id"]: k for k, r in enumerate(rows, 1)}  # the # of index.html
    done = [r for r in rows if r["status"] == "done" and r.get("K_S")]
    if not done:
        return []
    os.makedirs(folder, exist_ok=True)
    labels = len(done) <= 60
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.4))
    for ax, (key, title) in zip(axes, (("C_max_deg", "C_max (°)"), ("G_max", "G_max"),
                                       ("O_max", "O_max"))):
        for r in done:
            colour = "tab:red" if r["pareto"] else "tab:blue"
            ax.plot(r[key], r["K_S"], "o", color=colour, mfc=colour if r.get("eq3") else "none")
            if labels:
                ax.annotate(str(number[r["id"]]), (r[key], r["K_S"]), fontsize=6.5,
                            xytext=(3, 2), textcoords="offset points")
        # Eq. 3's maximum as the runs were judged by it (one line per value among them).
        for limit in sorted({r["thresholds"][key] for r in done if key in r.get("thresholds", {})}):
            ax.axvline(limit, color="gray", ls="--", lw=0.8)
        ax.set_xlabel(f"{title} (dashed: Eq. 3)")
        ax.set_ylabel("K_S")
        ax.yaxis.get_major_locator().set_params(integer=True)
        ax.grid(True, alpha=0.3)
    fig.suptitle("K_S against the largest errors (labels: # in index.html): red, the Pareto "
                 "front of the runs with Eq. 3; hollow, Eq. 3 fails", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "pareto.png"), dpi=100, metadata={"Software": None})
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4.4))
    for r in done:
        ax.plot(r["N"], r["N"] / r["K_S"], "o", color="tab:green" if r.get("eq3") else "tab:red")
        if labels:
            ax.annotate(str(number[r["id"]]), (r["N"], r["N"] / r["K_S"]), fontsize=6.5,
                        xytext=(3, 2), textcoords="offset points")
    ax.set_xlabel("N (elements)")
    ax.set_ylabel("N / K_S (green: Eq. 3 holds, red: fails)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "reuse.png"), dpi=100, metadata={"Software": None})
    plt.close(fig)
    return ["plots/pareto.png", "plots/reuse.png"]


def fmt(value, digits):
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


HTML_COLUMNS = (("N", 0), ("K_E", 0), ("K_D", 0), ("K_S", 0), ("K_S_paper_rule", 0),
                ("N_over_K_S", 1), ("C_avg_deg", 3), ("C_max_deg", 3), ("G_avg", 4),
                ("G_max", 4), ("O_avg", 4), ("O_max", 4), ("eq3", 0), ("max_distance_h", 2),
                ("worst_planarity_h", 3), ("stands", 0), ("geometric_safety_factor", 2))


def link(path):
    """A relative path as an href (^ and other characters percent-encoded)."""
    return html.escape(urllib.parse.quote(path))


def html_table(rows, number):
    axes = [a for a in AXES if any(r.get(a) is not None for r in rows)]
    head = ["#", "run", *axes, "status", *(c for c, _ in HTML_COLUMNS), "files"]
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"]
    for r in rows:
        run = html.escape(r["id"])
        if r.get("report"):
            run = f'<a href="{link(r["report"])}">{run}</a>'
        status = html.escape(r["status"] + (f": {r['error']}" if r.get("error") else ""))
        cells = [str(number[r["id"]]), run, *(html.escape(cell(r.get(a))) for a in axes), status]
        cells += [html.escape(fmt(r.get(c), d)) for c, d in HTML_COLUMNS]
        log = link(os.path.join("logs", r["id"] + ".log"))
        cells.append(f'<a href="{log}">log</a>')
        cls = ' class="front"' if r["pareto"] else ""
        out.append(f"<tr{cls}>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    return "\n".join(out + ["</table>"])


def index_html(study, rows, plots, partial):
    done = sum(r["status"] == "done" for r in rows)
    failed = sum(r["status"] == "failed" for r in rows)
    missing = len(rows) - done - failed
    front = [r for r in rows if r["pareto"]]
    number = {r["id"]: k for k, r in enumerate(rows, 1)}
    parts = [f"<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
             f"<title>{html.escape(study.name)}: voussoir study</title><style>"
             "body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse;"
             "font-size:12px}td,th{border:1px solid #ccc;padding:2px 5px;text-align:right}"
             "td:nth-child(2){text-align:left}tr.front{background:#fde8e8}img{max-width:100%}"
             "</style></head><body>",
             f"<h1>Study {html.escape(study.name)}</h1>",
             f"<p>{html.escape(study.description)}</p>" if study.description else "",
             f"<p>{len(rows)} runs: {done} done, {failed} failed, {missing} not finished"
             f"{' (the study stopped early)' if partial else ''}. Files: "
             '<a href="study.csv">study.csv</a>, <a href="study.json">study.json</a>, '
             '<a href="pareto.csv">pareto.csv</a>, <a href="study_times.csv">times</a>.</p>',
             "<h2>Pareto front</h2><p>Completed runs with Eq. 3 that no other beats in K_S, "
             "C_max, G_max and O_max together (shaded below).</p>", html_table(front, number),
             *(f'<p><img src="{p}" alt="{p}"></p>' for p in plots),
             "<h2>Every run</h2>", html_table(rows, number), "</body></html>\n"]
    return "\n".join(p for p in parts if p)


def counts(study, out):
    """(done, failed, missing): the runs' states from their records."""
    states = []
    for run in study.runs:
        record = read_json(os.path.join(out, "records", f"{run.id}.json")) or {}
        states.append(record.get("status", "missing"))
    return tuple(sum(s == k for s in states) for k in ("done", "failed", "missing"))
