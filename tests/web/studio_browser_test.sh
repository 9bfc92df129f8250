#!/usr/bin/env bash
# ctest StudioBrowser: tests/web/studio_browser_test.mjs under node (puppeteer-core from
# web/node_modules driving Debian's chromium). Exit 77 (ctest: skipped) without node.
#   tests/web/studio_browser_test.sh VOUSSOIR_BINARY
set -euo pipefail
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node not found (scripts/setup installs the npm pieces when node and npm are present)"
  exit 77
fi
exec node "$(dirname "${BASH_SOURCE[0]}")/studio_browser_test.mjs" "$1"
