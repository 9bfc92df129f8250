#!/usr/bin/python3
"""The catalogue of bad input (ctest BadInputs): runs every case of cases.txt against the
`voussoir` program and fails, listing them, for the cases whose exit status is not the
expected one (2: bad input), whose stderr is not one line "voussoir: error: ...", or whose
message does not match the case's regular expression (the file and line, or the option, and
what to do).

    run_bad_inputs.py VOUSSOIR [--show] [--only REGEX]

--show prints every case's stderr; --only runs the cases whose name matches REGEX.

cases.txt holds one case a line, "NAME | STATUS | COMMAND | REGEX" (blank lines and lines
starting with # are skipped). COMMAND is split like a shell line (shlex) and may name
{in} (this folder, the input files), {tmp} (a fresh folder of generated inputs, see
make_generated_inputs), {out} (an output directory of the case's own, not made), {data} (the
project's datasets/), {base} (a good base mesh) and {build} (a good output directory of
`voussoir build`). REGEX is searched for in stderr; it
is the rest of the line, so it may hold '|'. The placeholders may appear in REGEX too
(re-escaped).
"""

import argparse
import concurrent.futures
import os
import random
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CASE_TIMEOUT = 20  # seconds; a bad input must be refused quickly


def read_cases(path):
    """The cases of cases.txt as (name, status, command, regex, line number)."""
    cases = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        parts = [p.strip() for p in line.split(" | ", 3)]
        if len(parts) != 4 or not parts[1].isdigit():
            sys.exit(f"{path}:{number}: expected NAME | STATUS | COMMAND | REGEX")
        cases.append((parts[0], int(parts[1]), parts[2], parts[3], number))
    names = [c[0] for c in cases]
    for name in set(names):
        if names.count(name) > 1:
            sys.exit(f"{path}: case name {name} is used twice")
    return cases


def write_json(path, text):
    path.write_text(text)


def copy_build(build, tmp, name, edit=None, remove=None):
    """A copy of the good build directory, with build.json edited by `edit` (text -> text)
    and the file or folder `remove` removed."""
    target = tmp / name
    shutil.copytree(build, target)
    if edit:
        json_path = target / "build.json"
        json_path.write_text(edit(json_path.read_text()))
    if remove:
        victim = target / remove
        shutil.rmtree(victim) if victim.is_dir() else victim.unlink()
    return target


def replace_once(old, new):
    """An edit of build.json that replaces the first `old` by `new` (and insists it is there)."""

    def edit(text):
        if old not in text:
            sys.exit(f"run_bad_inputs: build.json has no {old!r} to replace")
        return text.replace(old, new, 1)

    return edit


def make_generated_inputs(cli, tmp):
    """The inputs that are made rather than kept: random bytes, directories where files are
    expected, files where directories are expected, and a good build with broken copies."""
    rng = random.Random(19)
    (tmp / "random.obj").write_bytes(bytes(rng.randrange(256) for _ in range(2000)))
    (tmp / "nul_in_comment.obj").write_bytes(b"# a comment\nv 0 0 0\nv 1 0 0\x00\nv 0 1 0\nf 1 2 3\n")
    (tmp / "utf16.obj").write_bytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode("utf-16"))
    (tmp / "directory.obj").mkdir()
    (tmp / "a_file").write_text("not a directory\n")
    (tmp / "no_build").mkdir()
    (tmp / "no_build" / "README").write_text("an empty directory, not a build\n")
    build = tmp / "build"
    result = subprocess.run(
        [cli, "build", "--base-mesh", str(ROOT / "datasets/elliptic-vault/base_mesh.obj"),
         "--thickness", "0.05", "--out", str(build), "--quiet"],
        capture_output=True, text=True, timeout=60)
    if result.returncode != 0:
        sys.exit(f"run_bad_inputs: the good build failed:\n{result.stderr}")
    copy_build(build, tmp, "build_truncated_json", edit=lambda t: t[: len(t) // 2])
    copy_build(build, tmp, "build_not_object", edit=lambda t: "[1, 2, 3]\n")
    copy_build(build, tmp, "build_no_parameters",
               edit=replace_once('"parameters"', '"settings"'))
    copy_build(build, tmp, "build_negative_thickness",
               edit=replace_once('"thickness": 0.05', '"thickness": -0.05'))
    copy_build(build, tmp, "build_string_ke", edit=replace_once('"K_E": 1', '"K_E": "one"'))
    copy_build(build, tmp, "build_wrong_count", edit=replace_once('"N": 72', '"N": 71'))
    copy_build(build, tmp, "build_no_base_mesh", remove="base_mesh.obj")
    copy_build(build, tmp, "build_no_json", remove="build.json")
    copy_build(build, tmp, "build_no_templates", remove="templates")
    copy_build(build, tmp, "build_no_structure", remove="structure_M_prime.obj")
    return build


def cli_commands(cli):
    """The subcommands that `voussoir --help` lists."""
    text = subprocess.run([cli, "--help"], capture_output=True, text=True, timeout=30).stdout
    section = text.split("Subcommands:\n", 1)[-1]
    return re.findall(r"^  ([a-z][a-z-]*) ", section, flags=re.M)


def expand(text, places, escape=False):
    for key, value in places.items():
        text = text.replace("{" + key + "}", re.escape(value) if escape else value)
    return text


def run_case(cli, case, places):
    """Runs one case; returns (name, problem or None, stderr, seconds)."""
    name, status, command, regex, _ = case
    places = dict(places, out=str(Path(places["tmp"]) / "out" / name))
    args = [expand(a, places) for a in shlex.split(command)]
    start = time.monotonic()
    try:
        result = subprocess.run([cli] + args, capture_output=True, text=True,
                                errors="replace", timeout=CASE_TIMEOUT, cwd=places["tmp"])
    except subprocess.TimeoutExpired:
        return name, f"no answer within {CASE_TIMEOUT} s", "", CASE_TIMEOUT
    seconds = time.monotonic() - start
    err = result.stderr
    problems = []
    if result.returncode != status:
        problems.append(f"exit status {result.returncode}, expected {status}")
    lines = err.splitlines()
    if len(lines) != 1 or not lines[0].startswith("voussoir: error: "):
        problems.append("stderr is not one line 'voussoir: error: ...'")
    if not re.search(expand(regex, places, escape=True), err):
        problems.append(f"stderr does not match /{regex}/")
    return name, "; ".join(problems) or None, err, seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cli", help="the voussoir program")
    parser.add_argument("--show", action="store_true", help="print every case's stderr")
    parser.add_argument("--only", help="run only the cases whose name matches this regex")
    args = parser.parse_args()
    cli = str(Path(args.cli).resolve())
    cases = read_cases(HERE / "cases.txt")
    if args.only:
        cases = [c for c in cases if re.search(args.only, c[0])]
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="bad_inputs.") as tmp_name:
        tmp = Path(tmp_name)
        build = make_generated_inputs(cli, tmp)
        places = {"in": str(HERE), "tmp": str(tmp), "data": str(ROOT / "datasets"),
                  "base": str(ROOT / "datasets/elliptic-vault/base_mesh.obj"),
                  "build": str(build)}
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
            results = list(pool.map(lambda c: run_case(cli, c, places), cases))
    failed = [(name, problem, err) for name, problem, err, _ in results if problem]
    for name, problem, err, seconds in results:
        if args.show:
            print(f"{name} ({seconds:.2f} s): {err.rstrip()}")
    for name, problem, err in failed:
        print(f"FAIL {name}: {problem}\n     stderr: {err.rstrip()}")
    commands = cli_commands(cli)
    used = {shlex.split(c[2])[0] for c in cases if c[2].strip()}
    missing = [c for c in commands if c not in used]
    if missing and not args.only:
        print(f"FAIL: no case for the command(s) {', '.join(missing)}")
    print(f"{len(cases) - len(failed)} of {len(cases)} bad-input cases right, covering "
          f"{len(commands) - len(missing)} of the {len(commands)} commands "
          f"({', '.join(commands)}), in {time.monotonic() - start:.1f} s")
    return 1 if failed or (missing and not args.only) else 0


if __name__ == "__main__":
    sys.exit(main())
