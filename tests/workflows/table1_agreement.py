#!/usr/bin/env python3
"""workflows/table1.yaml against the Table 1 harness, row for row.

    table1_agreement.py VOUSSOIR VOUSSOIR_TABLE1 [--rows 'r2*'] [--out DIR]
    table1_agreement.py --compare STUDY.csv TABLE1.csv

Runs the study (scripts/study, only the runs matching --rows: default the harness's --quick
rows 21 to 24, ours and theirs-mesh) and the harness on the same rows (voussoir_table1
--variants ours,theirs-mesh), then compares every run of the study with the harness's two
lines for it: `ours` (`theirs-mesh`) with the run's paper's rule (K_S_paper_rule and the
paper_rule_* errors) and `ours+joins` (`theirs-mesh+joins`) with its final K_S and errors;
N, K_E, K_D and, for ours, the optimized mesh's fidelity too. Numbers must be equal to the
bit (both files hold them in their shortest exact form). Prints each comparison; exits 0
when all agree, 1 on a difference, 77 without snakemake or the authors' data (skipped).
"""

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
from voussoir_scripts import data_dir  # noqa: E402

ERRORS = ("C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max", "eq3")
FIDELITY = ("max_distance_h", "mean_distance_h", "worst_planarity_h", "mean_planarity_h")


def number(text):
    """A CSV cell as a comparable value: None when empty, else a float (1/0 for verdicts)."""
    return None if text in ("", None) else float(text)


def pairs(variant):
    """(harness variant, harness column, study column) to compare for one study run."""
    out = []
    for line, prefix, ks in ((variant, "paper_rule_", "K_S_paper_rule"),
                             (variant + "+joins", "", "K_S")):
        out += [(line, k, k) for k in ("N", "K_E", "K_D")]
        out.append((line, "K_S", ks))
        out += [(line, e, prefix + e) for e in ERRORS]
        if variant == "ours":
            out += [(line, f, f) for f in FIDELITY]
    return out


def compare(study_csv, table1_csv):
    """Prints every comparison; returns the number of differences."""
    harness = {}
    with open(table1_csv, newline="") as f:
        for r in csv.DictReader(f):
            harness[(int(r["row"]), r["variant"])] = r
    differences = compared = 0
    with open(study_csv, newline="") as f:
        runs = list(csv.DictReader(f))
    for run in runs:
        row, variant = int(run["id"][1:3]), run["id"].rsplit("_", 1)[1]
        if run["status"] != "done":
            print(f"{run['id']}: {run['status']} {run['error']}")
            differences += 1
            continue
        bad = []
        for line, theirs, ours in pairs(variant):
            h = harness.get((row, line))
            if h is None:
                bad.append(f"no harness line {line}")
                break
            compared += 1
            if number(h[theirs]) != number(run[ours]):
                bad.append(f"{line} {theirs}: harness {h[theirs]}, study {run[ours]}")
        status = "agrees" if not bad else "DIFFERS: " + "; ".join(bad)
        ks = f"K_S {run['K_S_paper_rule']} / {run['K_S']}"
        print(f"row {row} {variant:<11} {ks:<12} {status}")
        differences += len(bad)
    print(f"table1_agreement: {len(runs)} runs, {compared} values compared, "
          f"{differences} differences")
    return differences


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("voussoir", nargs="?")
    p.add_argument("table1", nargs="?", help="the voussoir_table1 executable")
    p.add_argument("--rows", default="r2*",
                   help="study run ids, patterns (default r2*: the harness's --quick rows 21-24)")
    p.add_argument("--out", help="where to keep both outputs (default: a temporary folder)")
    p.add_argument("--compare", nargs=2, metavar=("STUDY_CSV", "TABLE1_CSV"))
    a = p.parse_args()
    if a.compare:
        return 1 if compare(*a.compare) else 0
    if not (a.voussoir and a.table1):
        p.error("give VOUSSOIR and VOUSSOIR_TABLE1 (or --compare)")
    if shutil.which("snakemake") is None:
        print("table1_agreement: snakemake not found (scripts/setup); skipped")
        return 77
    if not os.path.isdir(data_dir()):
        print(f"table1_agreement: {data_dir()} not found; skipped")
        return 77
    out = a.out or tempfile.mkdtemp(prefix="table1-agreement-")
    study = os.path.join(out, "study")
    subprocess.run([os.path.join(ROOT, "scripts", "study"),
                    os.path.join(ROOT, "workflows", "table1.yaml"), "--out", study,
                    "--voussoir", a.voussoir, "--runs", a.rows], check=True)
    with open(os.path.join(study, "study.csv"), newline="") as f:
        rows = sorted({int(r["id"][1:3]) for r in csv.DictReader(f)})
    subprocess.run([a.table1, "--rows", ",".join(map(str, rows)), "--variants", "ours,theirs-mesh",
                    "--quiet", "--out", os.path.join(out, "table1")], check=True,
                   env=dict(os.environ, VOUSSOIR_DATA_DIR=data_dir()))
    status = compare(os.path.join(study, "study.csv"), os.path.join(out, "table1", "table1.csv"))
    if not a.out:
        shutil.rmtree(out)
    return 1 if status else 0


if __name__ == "__main__":
    sys.exit(main())
