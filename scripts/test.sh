#!/usr/bin/env bash
# Installs what building and testing needs (scripts/install-test-deps.sh), builds with the
# tests and runs the whole suite. KEYBAKE_WERROR=ON makes warnings in keybake's own code
# errors (CI does). Builds into build/, or $KEYBAKE_BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
build="${KEYBAKE_BUILD_DIR:-build}"

scripts/install-test-deps.sh
scripts/build.sh -DKEYBAKE_TESTS=ON -DKEYBAKE_WERROR="${KEYBAKE_WERROR:-OFF}"
# every glTF the tests write goes through the Khronos validator (0 errors, 0 warnings)
export KEYBAKE_GLTF_VALIDATOR="$PWD/scripts/validate-gltf.sh"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" ||
  die "tests failed (exit $?)" "ctest's report is above; rerun one with: ctest --test-dir $build -R NAME --output-on-failure"
