#!/usr/bin/env bash
# Installs, builds and runs the whole test suite. KEYBAKE_WERROR=ON makes warnings in
# keybake's own code errors (CI does).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DKEYBAKE_TESTS=ON -DKEYBAKE_WERROR="${KEYBAKE_WERROR:-OFF}"
# every glTF the tests write goes through the Khronos validator (0 errors, 0 warnings)
export KEYBAKE_GLTF_VALIDATOR="$PWD/scripts/validate-gltf.sh"
ctest --test-dir build --output-on-failure -j"$(nproc)"
