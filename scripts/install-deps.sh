#!/usr/bin/env bash
# Installs what building and running keybake needs, from Debian 12's packages: the compiler
# and CMake, the libraries keybake links, OSMesa + OpenImageIO for `keybake render`,
# FFmpeg's libraries for its video outputs (libavcodec-dev libavformat-dev libswscale-dev:
# -o anim.mp4/.mov/.webm), fonts-dejavu-core (DejaVu Sans, the font of --label and the
# contact sheet's captions, found by path at run time), and pybind11 + Python's headers +
# numpy for the Python module (`import keybake`).
# Nothing for the tests (scripts/install-test-deps.sh adds those) and no network but the
# Debian mirror. Safe to re-run: it installs only what is missing, and prints nothing when
# nothing is. Needs root (or sudo) when something is missing.
set -euo pipefail
. "$(dirname "$0")/lib.sh"

packages=(
  build-essential cmake pkg-config
  libopenmesh-dev libcli11-dev nlohmann-json3-dev libmeshoptimizer-dev
  libosmesa6-dev libopenimageio-dev libfreetype-dev
  libavcodec-dev libavformat-dev libswscale-dev fonts-dejavu-core
  pybind11-dev python3-dev python3-numpy
)

mapfile -t missing < <(missing_packages "${packages[@]}")
apt_install "what keybake needs to build" "${missing[@]}"
