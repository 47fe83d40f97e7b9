#!/usr/bin/env bash
# Installs what building keybake needs (scripts/install-deps.sh: Debian packages only, no
# test tools, no npm), builds keybake without the tests, and bakes the shipped sample (a
# waving figure, 11 keyframes) into out/wave/ (one binary PLY per frame) and out/wave.glb
# (glTF with the animation). Builds into build/, or $KEYBAKE_BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
build="${KEYBAKE_BUILD_DIR:-build}"

scripts/install-deps.sh
scripts/build.sh -DKEYBAKE_TESTS=OFF
[ -x "$build/keybake" ] || die "the build finished but $build/keybake is missing" \
  "delete $build/ and re-run $0"

rm -rf out/wave
"$build/keybake" bake samples/wave -o out/wave/frame_%04d.ply ||
  die "baking samples/wave to out/wave/frame_%04d.ply failed (exit $?)" \
      "keybake's message is above; check that out/ is writable and has space"
"$build/keybake" bake samples/wave -o out/wave.glb ||
  die "baking samples/wave to out/wave.glb failed (exit $?)" \
      "keybake's message is above; check that out/ is writable and has space"
echo "Output: $(pwd)/out/wave/ ($(ls out/wave | wc -l) frames: open one in Blender, MeshLab or f3d)"
echo "        $(pwd)/out/wave.glb (morph targets + animation: drop it on any glTF viewer)"
