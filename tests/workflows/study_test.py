#!/usr/bin/env python3
"""Tests of the design studies (workflows/, scripts/study, docs/studies.md).

    study_test.py VOUSSOIR yaml          study files with mistakes: each refused with its message
    study_test.py VOUSSOIR end-to-end    workflows/small.yaml run locally: the aggregate, a
                                         rerun that runs nothing, a study killed and resumed,
                                         a failing run recorded, --rerun-failed (< 1 min)
    study_test.py VOUSSOIR dry-runs      every shipped study dry-run locally and with the
                                         slurm and generic profiles: each run's command,
                                         threads and resources printed (without the authors'
                                         data only small.yaml, then exit 77)
    study_test.py VOUSSOIR scheduler     workflows/small.yaml through the generic profile and
                                         through the Slurm executor, with fake schedulers (qsub;
                                         sbatch, sacct, srun) on PATH that record each job
                                         script and run it: the requests carry each run's
                                         threads, memory and time, the results equal a local run

Exits 0 when every check passes, 1 on a failure, 77 (skipped) without snakemake, or for
dry-runs without the authors' data (VOUSSOIR_DATA_DIR, scripts/lib/voussoir_scripts.py).
Runs scripts/study with the voussoir given, the way a user does.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.parse

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts", "lib"))
sys.path.insert(0, os.path.join(ROOT, "workflows", "lib"))
from voussoir_scripts import data_dir  # noqa: E402
import study_aggregate  # noqa: E402
import study_spec  # noqa: E402

STUDY = os.path.join(ROOT, "scripts", "study")
SMALL = os.path.join(ROOT, "workflows", "small.yaml")
SHIPPED = ("small", "fig12", "fig16", "table1")
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print(f"FAIL: {message}")
    return condition


def study(voussoir, *args, env=None):
    """scripts/study with args: (exit status, stdout + stderr)."""
    done = subprocess.run([STUDY, "--voussoir", voussoir, *args],
                          capture_output=True, text=True, env=env)
    return done.returncode, done.stdout + done.stderr


def read(path):
    with open(path, "rb") as f:
        return f.read()


# --- yaml -------------------------------------------------------------------------------------

BAD_STUDIES = [  # (YAML text, what the message must say)
    ("name: x\nproduct: {thicknesses: [1]}\n", "surfaces: expected a non-empty list"),
    ("surfaces: [{builtin: dome}]\nproduct: {thicknesses: [1], scales: [1]}\n", "missing 'name'"),
    ("name: x\ncolour: red\n", "unknown key 'colour'"),
    ("name: x\nsurfaces: [{builtin: dome}]\n", "give a 'product' of axes, explicit 'runs'"),
    ("name: x\nsurfaces: [{builtin: tower}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "unknown surface 'tower'"),
    ("name: x\nsurfaces: [{builtin: dome, height: 3}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "unknown key 'height' (parameters of dome"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 5^5}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "unknown tiling '5^5'"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [-1], scales: [1]}\n", "product.thicknesses[0]: expected a positive"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {scales: [1]}\n", "product: missing 'thicknesses'"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1]}\n", "needs scales or edges"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1], clusters: [[1]]}\n", "expected [K_E, K_D]"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1], merges: [fast]}\n", "no such name 'fast'"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "args: [--out, elsewhere]\nproduct: {thicknesses: [1], scales: [1]}\n",
     "--out is set by the study itself"),
    ("name: x\nsurfaces: [{file: nowhere.obj}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "not found:"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "merges: {m: {join_shapes: maybe}}\nproduct: {thicknesses: [1], scales: [1]}\n",
     "merges.m.join_shapes: expected true or false"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\nruns:\n"
     "  - {surface: dome, tiling: 4^4, scale: 1, thickness: 1}\n"
     "  - {surface: dome, tiling: 4^4, scale: 1, thickness: 1}\n", "already made by runs[0]"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\nruns:\n"
     "  - {surface: dome, tiling: 4^4, thickness: 1}\n", "one of scale, edge"),
    ("name: x\nsurfaces: [{base_mesh: '{study}/m.obj'}]\nruns:\n"
     "  - {surface: m, thickness: 1}\n", "not found:"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{files: '{study}/none/*.obj'}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "no file matches"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{archimedean: 4^4}]\n"
     "product: {thicknesses: [1], scales: [1], rotations: [a]}\n", "expected a number"),
    ("name: 'a b'\nsurfaces: [{builtin: dome}]\n", "bad name 'a b'"),
    ("name: x\nsurfaces: [{builtin: dome\n", "not valid YAML"),
    ("name: x\nsurfaces: [{builtin: dome}]\ntilings: [{file: '{nowhere}/t.obj'}]\n"
     "product: {thicknesses: [1], scales: [1]}\n", "bad placeholder"),
]


def test_yaml(voussoir, tmp):
    for k, (text, expected) in enumerate(BAD_STUDIES):
        path = os.path.join(tmp, f"bad{k}.yaml")
        with open(path, "w") as f:
            f.write(text)
        try:
            study_spec.load(path, voussoir, data_dir=tmp)
            check(False, f"bad{k}.yaml was accepted (expected: {expected})")
        except study_spec.StudyError as e:
            check(expected in str(e) and str(e).startswith(path),
                  f"bad{k}.yaml: message {str(e)!r} lacks {expected!r}")
    code, out = study(voussoir, os.path.join(tmp, "bad2.yaml"))
    check(code == 2 and "unknown key 'colour'" in out, f"scripts/study on a bad file: {out}")
    good = study_spec.load(SMALL, voussoir)
    check([r.id for r in good.runs] == ["dome_4^4_s2.5_t0.5_outer_default",
                                        "dome_4^4_s2_t0.5_outer_default"],
          f"small.yaml's runs: {[r.id for r in good.runs]}")
    def row(name, ks, c, g, o, eq3=True):
        return {"id": name, "status": "done", "eq3": eq3, "K_S": ks, "C_max_deg": c,
                "G_max": g, "O_max": o}
    front = study_aggregate.pareto_front([
        row("a", 3, 5, .01, .01), row("b", 4, 6, .02, .01), row("c", 2, 9, .01, .01),
        row("d", 1, 1, 0, 0, eq3=False), {"id": "e", "status": "failed"}])
    check(front == ["a", "c"], f"the Pareto front of a, b (dominated by a), c, d (no Eq. 3): "
                               f"{front}")


# --- end-to-end -------------------------------------------------------------------------------

FAILING = """name: failing
surfaces: [{builtin: dome}]
tilings: [{archimedean: 4^4}]
runs:
  - {id: good, surface: dome, tiling: 4^4, scale: 2.5, thickness: 0.5}
  - {id: too_thick, surface: dome, tiling: 4^4, scale: 2.5, thickness: 50}
"""


def records(out):
    folder = os.path.join(out, "records")
    return {f: os.stat(os.path.join(folder, f)).st_mtime_ns for f in sorted(os.listdir(folder))}


def test_end_to_end(voussoir, tmp):
    out = os.path.join(tmp, "small")
    start = time.monotonic()
    code, log = study(voussoir, SMALL, "--out", out, "--jobs", "2")
    if not check(code == 0, f"small.yaml: exit {code}\n{log[-3000:]}"):
        return
    with open(os.path.join(out, "study.json")) as f:
        summary = json.load(f)
    runs = summary["runs"]
    check([r["status"] for r in runs] == ["done", "done"], f"statuses: {runs}")
    check([r["id"] for r in runs] == sorted(r["id"] for r in runs), "rows sorted by id")
    for r in runs:
        check(r["N"] > 0 and r["K_S"] > 0 and r["eq3"] is True and r["stands"] is not None
              and r["max_distance_h"] is not None, f"row {r['id']}: {r}")
        check(os.path.isfile(os.path.join(out, r["report"])), f"{r['report']} missing")
        check(urllib.parse.quote(r["report"]) in read(os.path.join(out, "index.html")).decode(),
              f"index.html does not link {r['report']}")
    check(not os.path.exists(os.path.join(out, "runs", ".staging")) or
          not os.listdir(os.path.join(out, "runs", ".staging")), "staging left behind")
    csv_first, before = read(os.path.join(out, "study.csv")), records(out)
    print(f"end-to-end: small.yaml in {time.monotonic() - start:.1f} s")

    code, log = study(voussoir, SMALL, "--out", out)
    check(code == 0 and "\nrule run:" not in log, f"a second run ran again:\n{log[-2000:]}")
    check(records(out) == before, "a second run rewrote records")
    check(read(os.path.join(out, "study.csv")) == csv_first, "study.csv changed on a rerun")

    killed = os.path.join(tmp, "killed")
    test_kill(voussoir, killed)
    check(read(os.path.join(killed, "study.csv")) == csv_first,
          "study.csv after a kill and a resume (one job at a time) differs from the first")
    test_failure(voussoir, tmp)


def test_kill(voussoir, out):
    """Kills the study (SIGKILL, the whole process group) once one run has finished; the
    study run again runs only what had not finished."""
    p = subprocess.Popen([STUDY, SMALL, "--out", out, "--jobs", "1",
                          "--voussoir", voussoir], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    folder = os.path.join(out, "records")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and p.poll() is None:
        if os.path.isdir(folder) and [f for f in os.listdir(folder) if f.endswith(".json")]:
            break
        time.sleep(0.05)
    time.sleep(0.3)  # past the moment Snakemake takes the run as finished
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    finished = {f: t for f, t in records(out).items() if f.endswith(".json")}
    check(len(finished) >= 1, "no run had finished before the kill")
    print(f"end-to-end: killed with {len(finished)} of 2 runs finished")
    for d in os.listdir(os.path.join(out, "runs")):
        if d != ".staging":
            check(os.path.isfile(os.path.join(out, "runs", d, "run.json")),
                  f"runs/{d} incomplete after the kill")
    code, log = study(voussoir, SMALL, "--out", out, "--jobs", "1")
    check(code == 0, f"the resumed study: exit {code}\n{log[-3000:]}")
    after = records(out)
    for f, t in finished.items():
        check(after.get(f) == t, f"{f} was run again after the kill")
    check(len(after) == 2, f"records after the resume: {sorted(after)}")


def test_failure(voussoir, tmp):
    path = os.path.join(tmp, "failing.yaml")
    with open(path, "w") as f:
        f.write(FAILING)
    out = os.path.join(tmp, "failing")
    code, log = study(voussoir, path, "--out", out)
    check(code == 0 and "1 done, 1 failed" in log, f"a failing run: exit {code}\n{log[-3000:]}")
    with open(os.path.join(out, "records", "too_thick.json")) as f:
        record = json.load(f)
    check(record["status"] == "failed" and record["exit_code"] == 2
          and record["error"].startswith("voussoir: error:"), f"record: {record}")
    with open(os.path.join(out, "study.json")) as f:
        rows = {r["id"]: r for r in json.load(f)["runs"]}
    check(rows["too_thick"]["status"] == "failed" and rows["too_thick"]["error"] == record["error"]
          and rows["good"]["status"] == "done", f"aggregate rows: {rows}")
    check(not os.path.exists(os.path.join(out, "runs", "too_thick")),
          "a failed run left a directory")
    before = records(out)
    code, log = study(voussoir, path, "--out", out)
    check(code == 0 and records(out) == before, "a recorded failure ran again without being asked")
    code, log = study(voussoir, path, "--out", out, "--rerun-failed")
    after = records(out)
    check(code == 0 and "1 failed runs to run again" in log
          and after["too_thick.json"] != before["too_thick.json"]
          and after["good.json"] == before["good.json"], f"--rerun-failed:\n{log[-2000:]}")


# --- dry-runs and schedulers ------------------------------------------------------------------

def test_dry_runs(voussoir, tmp):
    """Every shipped study (only small.yaml without the authors' data: then False)."""
    have_data = os.path.isdir(data_dir())
    for name in SHIPPED if have_data else ("small",):
        path = os.path.join(ROOT, "workflows", f"{name}.yaml")
        runs = study_spec.load(path, voussoir, data_dir=data_dir()).runs
        for profile in (None, "slurm", "generic"):
            args = [path, "--out", os.path.join(tmp, f"dry-{name}"), "--dry-run"]
            code, log = study(voussoir, *args, *(["--profile", profile] if profile else []))
            label = f"{name}.yaml dry-run{' --profile ' + profile if profile else ''}"
            if not check(code == 0, f"{label}: exit {code}\n{log[-2000:]}"):
                continue
            check(log.count("\nrule run:") == len(runs), f"{label}: not {len(runs)} run jobs")
            for r in runs:
                check(f"wildcards: id={r.id}\n" in log, f"{label}: no job {r.id}")
                check(f"mem_mb={r.mem_mb}," in log and f"runtime={r.runtime}" in log,
                      f"{label}: {r.id}'s resources not printed")
                # Locally the runs share this machine's cores; on a cluster each job asks
                # for its own threads.
                threads = r.threads if profile else min(r.threads, len(os.sched_getaffinity(0)))
                job = [b for b in log.split("\nrule ") if f"wildcards: id={r.id}\n" in b]
                check(job and f" --threads {threads} " in job[0],
                      f"{label}: {r.id} does not run on {threads} threads")
            check(log.count(f"{voussoir} run ") >= len(runs), f"{label}: commands not printed")
        print(f"dry-runs: {name}.yaml, {len(runs)} runs: local, slurm, generic")
    return have_data


FAKE_QSUB = """#!/usr/bin/env bash
# A fake PBS qsub: records its arguments and the job script, runs the script, prints an id.
n=$(ls "$FAKE_LOG" | wc -l)
printf '%s\\n' "$@" > "$FAKE_LOG/submission_$n.args"
cp "${@: -1}" "$FAKE_LOG/submission_$n.sh"
bash "${@: -1}" > "$FAKE_LOG/submission_$n.out" 2>&1
echo "$n.fake"
"""
FAKE_SBATCH = """#!/usr/bin/env bash
# A fake sbatch: records its arguments, runs the --wrap command, prints the job id.
n=$(ls "$FAKE_LOG" | wc -l)
printf '%s\\n' "$@" > "$FAKE_LOG/sbatch_$n.args"
for a in "$@"; do case "$a" in --wrap=*) wrap="${a#--wrap=}" ;; esac; done
if bash -c "$wrap" > "$FAKE_LOG/sbatch_$n.out" 2>&1; then s=COMPLETED; else s=FAILED; fi
echo "$s" > "$FAKE_LOG/state_$n"
echo "Submitted batch job $n"
"""
FAKE_SACCT = """#!/usr/bin/env bash
# A fake sacct -P -n --format=JobIdRaw,State -j ID.
for a in "$@"; do id="$a"; done
echo "$id|$(cat "$FAKE_LOG/state_$id")"
"""
FAKE_SRUN = """#!/usr/bin/env bash
# A fake srun: drops its own options, runs the command.
while [[ "$1" == -* ]]; do shift; done
exec "$@"
"""
FAKE_SINFO = "#!/usr/bin/env bash\necho 'fake*'\n"
FAKE_SACCTMGR = "#!/usr/bin/env bash\necho none\n"  # the accounts of the user


def fake_tools(folder, tools):
    os.makedirs(folder, exist_ok=True)
    for name, text in tools.items():
        path = os.path.join(folder, name)
        with open(path, "w") as f:
            f.write(text)
        os.chmod(path, 0o755)


def scheduler_env(tmp, tools, name):
    bin_dir, log = os.path.join(tmp, f"{name}-bin"), os.path.join(tmp, f"{name}-log")
    fake_tools(bin_dir, tools)
    os.makedirs(log, exist_ok=True)
    return dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}", FAKE_LOG=log), log


def submissions(log, suffix):
    out = []
    for f in sorted(os.listdir(log)):
        if f.endswith(suffix):
            with open(os.path.join(log, f)) as fh:
                out.append(fh.read().split("\n"))
    return out


def test_scheduler(voussoir, tmp):
    runs = study_spec.load(SMALL, voussoir).runs
    local = os.path.join(tmp, "local")
    code, log = study(voussoir, SMALL, "--out", local)
    check(code == 0, f"local run: {log[-2000:]}")
    # The generic profile with a fake PBS qsub.
    env, log_dir = scheduler_env(tmp, {"qsub": FAKE_QSUB}, "pbs")
    out = os.path.join(tmp, "generic")
    code, log = study(voussoir, SMALL, "--out", out, "--profile", "generic", env=env)
    check(code == 0, f"generic profile: exit {code}\n{log[-3000:]}")
    subs = submissions(log_dir, ".args")
    check(len(subs) == len(runs), f"generic: {len(subs)} jobs submitted, not {len(runs)}")
    for r in runs:
        want = f"nodes=1:ppn={r.threads},mem={r.mem_mb}mb,walltime={r.runtime // 60}:" \
               f"{r.runtime % 60:02d}:00"
        scripts = [read(os.path.join(log_dir, f)).decode() for f in os.listdir(log_dir)
                   if f.endswith(".sh")]
        mine = [s for s in subs if any(r.id in sc and want in " ".join(s) for sc in scripts)]
        check(any(want in a for s in subs for a in s), f"generic: no request {want} for {r.id}")
        check(mine, f"generic: no job script for {r.id}")
    check(read(os.path.join(out, "study.csv")) == read(os.path.join(local, "study.csv")),
          "generic: study.csv differs from the local run's")
    # Snakemake's Slurm executor with fake sbatch, sacct, srun and sinfo.
    env, log_dir = scheduler_env(tmp, {"sbatch": FAKE_SBATCH, "sacct": FAKE_SACCT,
                                       "srun": FAKE_SRUN, "sinfo": FAKE_SINFO,
                                       "sacctmgr": FAKE_SACCTMGR}, "slurm")
    env.setdefault("USER", "study-test")
    out = os.path.join(tmp, "slurm")
    code, log = study(voussoir, SMALL, "--out", out, "--profile", "slurm", "--",
                      "--default-resources", "slurm_account=none", env=env)
    check(code == 0, f"slurm profile: exit {code}\n{log[-3000:]}")
    subs = submissions(log_dir, ".args")
    check(len(subs) == len(runs), f"slurm: {len(subs)} jobs submitted, not {len(runs)}")
    for r in runs:
        want = [f"--cpus-per-task={r.threads}", f"--mem {r.mem_mb}", f"-t {r.runtime}"]
        joined = [" ".join(s) for s in subs if any(r.id in a for a in s)]
        check(joined and all(w in joined[0] for w in want), f"slurm: {r.id}: {joined} lacks {want}")
    check(read(os.path.join(out, "study.csv")) == read(os.path.join(local, "study.csv")),
          "slurm: study.csv differs from the local run's")
    print(f"scheduler: {len(runs)} jobs through the generic profile and the Slurm executor")


def main(argv):
    if len(argv) != 3 or argv[2] not in ("yaml", "end-to-end", "dry-runs", "scheduler"):
        print(__doc__)
        return 2
    voussoir, what = os.path.abspath(argv[1]), argv[2]
    if what != "yaml" and shutil.which("snakemake") is None:
        print("study_test: snakemake not found (Debian's package snakemake, scripts/setup); "
              "skipped")
        return 77
    with tempfile.TemporaryDirectory(prefix="study-test-") as tmp:
        complete = {"yaml": test_yaml, "end-to-end": test_end_to_end, "dry-runs": test_dry_runs,
                    "scheduler": test_scheduler}[what](voussoir, tmp)
    if FAILURES:
        print(f"study_test {what}: {len(FAILURES)} failures")
        return 1
    if complete is False:
        print(f"study_test {what}: the authors' data is absent ({data_dir()}; scripts/get-data): "
              "only small.yaml was dry-run; skipped")
        return 77
    print(f"study_test {what}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
