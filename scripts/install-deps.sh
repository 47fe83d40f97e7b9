#!/usr/bin/env bash
# Installs what keybake needs to build and test, from Debian 12's packages. Safe to re-run:
# it installs only what is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libopenmesh-dev libcli11-dev nlohmann-json3-dev libtinygltf-dev libmeshoptimizer-dev
  libosmesa6-dev libopenimageio-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# node + npm run the Khronos glTF-Validator in the tests; a machine may already have a
# Node.js with its own npm (then Debian's npm package would conflict with it).
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "keybake: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Khronos glTF-Validator (npm), into build/node_modules (git-ignored): the tests run every
# glTF they write through it (scripts/validate-gltf.sh).
validator_version=2.0.0-dev.3.10
prefix="${KEYBAKE_NODE_PREFIX:-$(cd "$(dirname "$0")/.." && pwd)/build}"
if [ ! -f "$prefix/node_modules/gltf-validator/package.json" ]; then
  echo "keybake: installing gltf-validator@$validator_version into $prefix"
  mkdir -p "$prefix"
  npm install --prefix "$prefix" --no-audit --no-fund --silent "gltf-validator@$validator_version"
fi
