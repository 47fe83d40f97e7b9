#!/usr/bin/env bash
# Installs what building keybake needs (scripts/install-deps.sh), then what the tests and the
# CI checks add:
#   libgtest-dev                 the test suite (GoogleTest)
#   libtinygltf-dev              the glTF tests read back what the writer wrote
#   clang, libclang-rt-14-dev    the ASan/UBSan and libFuzzer builds (scripts/ci-hardening.sh)
#   python3                      scripts/check-corpus.py (.ci/run)
#   nodejs, npm                  run the Khronos glTF-Validator (scripts/validate-gltf.sh);
#                                skipped when npm is already on the PATH (a Node.js with its
#                                own npm, which Debian's npm package would conflict with)
#   gltf-validator (npm)         from the npm registry into build/node_modules (git-ignored),
#                                or $KEYBAKE_NODE_PREFIX/node_modules
#   python3-pytest               the Python module's tests (tests/python/test_module.py)
#   blender                      the Blender add-on's test, in Blender 3.4 itself, headless
#                                (tests/python/blender_addon_test.sh)
#   ffmpeg                       ffprobe and ffmpeg read back the videos keybake render writes
#                                (frame count, rate, colour tags; frames decoded for PSNR)
#   chromium                     the review page (--html) opened headless and offline, its
#                                video played, a screenshot taken
#   slurm-wlm, munge             a single-node Slurm (scripts/slurm-local.sh) for the farm
#                                test (tests/farm/slurm_farm_test.sh: docs/farm.md's job array)
# Safe to re-run: it installs only what is missing. Needs root (or sudo) when a Debian
# package is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib.sh"

"$here/install-deps.sh"

packages=(libgtest-dev libtinygltf-dev clang libclang-rt-14-dev slurm-wlm munge python3-pytest
  blender ffmpeg chromium)
mapfile -t missing < <(missing_packages "${packages[@]}")
command -v python3 >/dev/null 2>&1 || missing+=(python3)
{ command -v npm >/dev/null 2>&1 && command -v node >/dev/null 2>&1; } || missing+=(nodejs npm)
apt_install "what the tests need" "${missing[@]}"

# The Khronos glTF-Validator: the tests run every glTF they write through it.
validator_version=2.0.0-dev.3.10  # the version scripts/validate-gltf.sh installs
prefix="${KEYBAKE_NODE_PREFIX:-$(cd "$here/.." && pwd)/build}"
if [ ! -f "$prefix/node_modules/gltf-validator/package.json" ]; then
  step "installing gltf-validator@$validator_version (npm registry) into $prefix"
  mkdir -p "$prefix" || die "cannot create $prefix for gltf-validator" \
    "set KEYBAKE_NODE_PREFIX to a folder you can write to"
  log=$(new_log npm)
  rc=0
  npm install --prefix "$prefix" --no-audit --no-fund --no-update-notifier \
    "gltf-validator@$validator_version" >"$log" 2>&1 || rc=$?
  if [ "$rc" -eq 0 ] && [ ! -f "$prefix/node_modules/gltf-validator/package.json" ]; then
    echo "(npm exited 0 but $prefix/node_modules/gltf-validator/package.json is missing)" >>"$log"
    rc=1
  fi
  if [ "$rc" -ne 0 ]; then
    show_log "$log"
    reason="npm install failed"
    if grep -qE "ENOTFOUND|EAI_AGAIN|ETIMEDOUT|ECONNREFUSED|ECONNRESET|ENETUNREACH|EHOSTUNREACH|network|proxy" "$log"; then
      reason="the npm registry could not be reached"
    fi
    die "$reason: gltf-validator@$validator_version was not installed (exit $rc; full log: $log)" \
      "the tests need it to check every glTF they write: retry when the registry is reachable (or set npm_config_registry to a mirror), or set KEYBAKE_NODE_PREFIX to a folder whose node_modules/ already holds gltf-validator@$validator_version"
  fi
  rm -f "$log"
fi
