#!/usr/bin/env bash
# Installs, builds and bakes the shipped sample (a waving figure, 11 keyframes) into
# out/wave/ (one binary PLY per frame) and out/wave.glb (glTF with the animation).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DKEYBAKE_TESTS=OFF
rm -rf out/wave
build/keybake bake samples/wave -o out/wave/frame_%04d.ply
build/keybake bake samples/wave -o out/wave.glb
echo "Output: $(pwd)/out/wave/ ($(ls out/wave | wc -l) frames: open one in Blender, MeshLab or f3d)"
echo "        $(pwd)/out/wave.glb (morph targets + animation: drop it on any glTF viewer)"
