#!/usr/bin/env bash
# scripts/get-data from a local copy of the authors' data ($VOUSSOIR_DATA_DIR, else data/upstream
# when scripts/get-data has put it there; exit 77, ctest's skip, without either) into temporary destinations: the copy verifies and installs, a second run
# is a no-op, a copy with one byte changed is refused naming the file and nothing is written,
# a missing file is named, a tar.gz of the copy installs, and a file that is not an archive,
# a missing source and a destination the script did not write are refused.
#   tests/scripts/get_data_test.sh [REPOSITORY_ROOT]
set -euo pipefail
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
get="$root/scripts/get-data"
src="${VOUSSOIR_DATA_DIR:-}"
[[ -z "$src" && -d "$root/data/upstream" ]] && src="$root/data/upstream"
if [[ -z "$src" || ! -d "$src" ]]; then
  echo "get_data_test: skipped: the authors' data is absent: run scripts/get-data or set" \
    "VOUSSOIR_DATA_DIR to a copy of it (../shared/data/upstream here)"
  exit 77
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
files="$(wc -l <"$root/data/manifest.sha256")"
failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }

# run NAME ARGS...: runs scripts/get-data, keeping its exit status in $status and its
# stdout and stderr together in $tmp/NAME.log.
run() {
  local name="$1"
  shift
  status=0
  "$get" "$@" >"$tmp/$name.log" 2>&1 || status=$?
  sed "s/^/  [$name] /" "$tmp/$name.log"
}
expect() {  # expect NAME STATUS TEXT: the run's status and a line of its output
  [[ "$status" == "$2" ]] || fail "$1: exit status $status, expected $2"
  grep -qF -- "$3" "$tmp/$1.log" || fail "$1: no '$3' in its output"
}
# The destination's directory holds only what is named (no staging left behind).
only() {
  local dir="$1"
  shift
  local got want
  got="$(ls -A "$dir" | LC_ALL=C sort | tr '\n' ' ')"
  want="$(printf '%s\n' "$@" | LC_ALL=C sort | tr '\n' ' ')"
  [[ "$got" == "$want" ]] || fail "$dir holds '$got', expected '$want'"
}

mkdir "$tmp/out"
run first --dest "$tmp/out/a" "$src"
expect first 0 "$files files from $src verified and installed in $tmp/out/a"
run check --check --dest "$tmp/out/a"
expect check 0 "all $files files verified"
(cd "$tmp/out/a" && sha256sum --quiet -c "$root/data/manifest.sha256") ||
  fail "sha256sum -c of the installed copy"
stamp="$(stat -c %Y.%i "$tmp/out/a/.get-data")"
run again --dest "$tmp/out/a" "$src"
expect again 0 "already present and verified"
[[ "$(stat -c %Y.%i "$tmp/out/a/.get-data")" == "$stamp" ]] || fail "the second run rewrote the data"

# One byte changed in a copy of the source: refused, the file named, nothing written.
cp -r "$src" "$tmp/corrupt"
victim="Model_remeshed/Dome_F45.obj"
printf 'X' | dd of="$tmp/corrupt/$victim" bs=1 seek=20 conv=notrunc status=none
run corrupt --dest "$tmp/out/b" "$tmp/corrupt"
expect corrupt 1 "checksum mismatch: 1 of $files files"
expect corrupt 1 "  $victim"
[[ ! -e "$tmp/out/b" ]] || fail "the corrupt source left $tmp/out/b"

# A missing file: named, nothing written.
rm "$tmp/corrupt/$victim"
run missing --dest "$tmp/out/b" "$tmp/corrupt"
expect missing 1 "1 of $files files of the manifest are missing"
expect missing 1 "  $victim"

# A tar.gz of the source, with its folder inside.
tar -czf "$tmp/upstream.tar.gz" -C "$(dirname "$src")" "$(basename "$src")"
run archive --dest "$tmp/out/c" "$tmp/upstream.tar.gz"
expect archive 0 "$files files from $tmp/upstream.tar.gz verified and installed"

# Refusals: not an archive, no such source, a directory the script did not write.
echo "not an archive" >"$tmp/fake.tar.gz"
run fake --dest "$tmp/out/d" "$tmp/fake.tar.gz"
expect fake 1 "is not a readable tar archive"
run nosource --dest "$tmp/out/d" "$tmp/no-such-dir"
expect nosource 1 "SOURCE '$tmp/no-such-dir' not found"
mkdir "$tmp/out/mine" && echo keep >"$tmp/out/mine/notes.txt"
run foreign --dest "$tmp/out/mine" "$src"
expect foreign 1 "was not written by scripts/get-data"
[[ "$(cat "$tmp/out/mine/notes.txt")" == keep ]] || fail "a foreign destination was changed"

only "$tmp/out" a c mine
if ((failures)); then
  echo "get_data_test: $failures failures"
  exit 1
fi
echo "get_data_test: scripts/get-data verified, no-op on a second run, refused a corrupt and an" \
  "incomplete copy, a fake archive, a missing source and a foreign destination, installed a tar.gz"
