#!/usr/bin/env bash
# ctest GltfValidator: `voussoir run --gltf` on a small shell, then the Khronos glTF-Validator
# (npm gltf-validator, in web/node_modules) must report no errors and no warnings.
# Exit 77 (ctest: skipped) without node or the validator.
#   tests/web/gltf_validator_test.sh VOUSSOIR_BINARY
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (scripts/setup installs the npm pieces when node and npm are present)"
  exit 77
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$1" run --scale 2 --no-merge --quiet --out "$tmp/out" --gltf "$tmp/shell.glb"
node "$here/validate_gltf.mjs" "$tmp/shell.glb"
