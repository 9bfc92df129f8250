"""One run of a study, as the Snakefile's rule `run` calls it (not a command of its own):

    python3 workflows/lib/run_job.py --id ID --record records/ID.json --log logs/ID.log \
        -- VOUSSOIR run ARGS... --threads N --out runs/.staging/ID

Runs the command (in the study's output directory, the current one; its --out is
staging_dir(ID)), its output and errors into the log; on success renames the staging
directory to runs/ID. Then writes the record records/ID.json (atomically, last): {"id",
"status": "done" or "failed", "exit_code", "error" (the failure's message), "seconds",
"max_rss_mb" (the run's peak resident memory, MiB: what to ask a cluster for), "threads"}.
A failing run is a record, not a failed job: the study goes on, and the aggregate lists it.
So after a kill a run is either complete (runs/ID and its record) or absent, and runs again.
Exits 0 unless the job itself breaks (or is terminated: then there is no record).
"""

import argparse
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "lib"))
from voussoir_scripts import write_text_atomically  # noqa: E402


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--id", required=True)
    p.add_argument("--record", required=True)
    p.add_argument("--log", required=True)
    p.add_argument("command", nargs=argparse.REMAINDER)
    a = p.parse_args()
    if a.command[:1] == ["--"]:
        a.command = a.command[1:]
    if not a.command:
        p.error("no command after --")
    return a


def staging_dir(run_id):
    """Where a run writes before it is complete (relative to the study's directory)."""
    return os.path.join("runs", ".staging", run_id)


def remove(path):
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path)
    elif os.path.lexists(path):
        os.remove(path)


def error_message(log_path, code):
    """The run's error: its `voussoir: error:` line, else its last line, else the status."""
    try:
        with open(log_path, encoding="utf-8", errors="replace") as f:
            lines = [line.strip() for line in f if line.strip()]
    except OSError:
        lines = []
    errors = [line for line in lines if line.startswith("voussoir: error:")]
    if errors:
        return errors[-1]
    if code < 0:
        return f"killed by signal {-code} ({signal.Signals(-code).name})"
    return lines[-1] if lines else f"exit status {code}"


def run(command, log_path):
    """Runs command with its output into log_path; terminating this process stops it too."""
    os.makedirs(os.path.dirname(log_path) or ".", exist_ok=True)
    with open(log_path, "w", encoding="utf-8") as log:
        log.write("+ " + " ".join(command) + "\n")
        log.flush()
        child = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)

        def stop(signum, _frame):
            child.terminate()
            child.wait()
            sys.exit(128 + signum)

        signal.signal(signal.SIGTERM, stop)
        signal.signal(signal.SIGINT, stop)
        return child.wait()


def main():
    a = parse_args()
    final = os.path.join("runs", a.id)
    staging = staging_dir(a.id)
    if a.command[-2:] != ["--out", staging]:
        sys.exit(f"run_job: the command must end with --out {staging}")
    remove(staging)
    remove(final)  # an earlier run of this id: the new one replaces it, or none is left
    os.makedirs(os.path.dirname(staging), exist_ok=True)
    start = time.monotonic()
    code = run(a.command, a.log)
    seconds = round(time.monotonic() - start, 3)
    record = {"id": a.id, "exit_code": code}
    if code == 0 and os.path.isfile(os.path.join(staging, "run.json")):
        os.rename(staging, final)
        record["status"] = "done"
    else:
        remove(staging)
        record["status"] = "failed"
        record["error"] = error_message(a.log, code) if code != 0 else "no run.json written"
    record["seconds"] = seconds
    record["max_rss_mb"] = round(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024, 1)
    if "--threads" in a.command:
        record["threads"] = int(a.command[a.command.index("--threads") + 1])
    write_text_atomically(a.record, json.dumps(record, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
