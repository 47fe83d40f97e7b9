#!/usr/bin/env bash
# The Blender add-on in Blender itself, headless (tests/python/blender_addon_script.py).
# Usage: blender_addon_test.sh MODULE_DIR ADDON.py  (MODULE_DIR: the folder holding keybake/)
# Exit 77 (skipped) when Blender is not installed; Blender's preferences and installed add-ons
# go to a temporary folder, never the user's.
set -euo pipefail
module_dir=$1 addon=$2
here="$(cd "$(dirname "$0")" && pwd)"
if ! command -v blender >/dev/null 2>&1; then
  echo "SKIP: blender is not installed (scripts/install-test-deps.sh installs it)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export BLENDER_USER_CONFIG="$tmp/config" BLENDER_USER_SCRIPTS="$tmp/scripts"
export KEYBAKE_PYTHONPATH="$module_dir"
rc=0
blender -b --factory-startup --python-exit-code 1 --python "$here/blender_addon_script.py" \
  -- "$addon" >"$tmp/log" 2>&1 || rc=$?
grep -v "^Color management:" "$tmp/log" || true
echo "blender exited $rc"
exit "$rc"
