#!/usr/bin/env python3
"""Checks that lib/voussoir includes only downwards, in the order docs/architecture.md gives.

    tests/include_order_test.py REPOSITORY_ROOT

docs/architecture.md holds one line of the form (in a code block after "Include order"):

    geometry < mesh < io < solver, cluster, remesh < shell < ...

A file in folder A may include a header of folder B only when B comes before A (folders
separated by commas are at the same level and do not include each other), or from A itself.
Headers at the top (voussoir/progress.h) may be included from anywhere; the umbrella header
voussoir/voussoir.h may include everything and be included by nothing in lib/. Exits 1 and
lists every include against the order, or a folder the order does not name.
"""
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s+"voussoir/([^"]+)"')
UMBRELLA = "voussoir.h"


def read_order(architecture: Path):
    """{folder: level} from the line after the "Include order" heading's code block."""
    text = architecture.read_text()
    at = text.find("Include order")
    if at < 0:
        sys.exit(f"{architecture}: no 'Include order' section")
    block = re.search(r"```[^\n]*\n(.*?)```", text[at:], re.S)
    if not block:
        sys.exit(f"{architecture}: no code block after 'Include order'")
    line = " ".join(block.group(1).split())
    levels = {}
    for level, group in enumerate(line.split("<")):
        for folder in group.split(","):
            folder = folder.strip()
            if not re.fullmatch(r"[a-z_]+", folder):
                sys.exit(f"{architecture}: '{folder}' in the include order is not a folder name")
            levels[folder] = level
    return levels


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = Path(argv[1])
    levels = read_order(root / "docs" / "architecture.md")
    lib = root / "lib" / "voussoir"
    problems = []
    folders = sorted(p.name for p in lib.iterdir() if p.is_dir())
    for folder in folders:
        if folder not in levels:
            problems.append(f"lib/voussoir/{folder}/ is not in docs/architecture.md's include order")
    for path in sorted(lib.rglob("*")):
        if path.suffix not in (".h", ".cpp") or not path.is_file():
            continue
        rel = path.relative_to(lib)
        here = rel.parts[0] if len(rel.parts) > 1 else None  # None: a top-level header
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            parts = target.split("/")
            where = f"lib/voussoir/{rel}:{n}: includes voussoir/{target}"
            if len(parts) == 1:  # a top-level header
                if target == UMBRELLA and here is not None:
                    problems.append(f"{where}: the umbrella header is for users, not for the library")
                continue
            if here is None:
                continue  # the umbrella header (or progress.h) may include any stage
            there = parts[0]
            if there == here or there not in levels or here not in levels:
                continue  # unknown folders are reported above
            if levels[there] >= levels[here]:
                relation = "the same level as" if levels[there] == levels[here] else "after"
                problems.append(f"{where}: {there}/ comes {relation} {here}/ in the include order")
    for p in problems:
        print(p)
    if problems:
        print(f"include order: {len(problems)} problem(s); the order is in docs/architecture.md")
        return 1
    print(f"include order: {len(folders)} folders, every include goes downwards")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
