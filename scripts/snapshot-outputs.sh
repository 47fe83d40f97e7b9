#!/usr/bin/env bash
# Writes every output type x scheme (and the render outputs) of the shipped sample and two
# generated pose sets into OUTDIR, and their sha256 list into OUTDIR.sha256: run it with the
# binary before and after a change that must not change behaviour, then diff the lists.
#   scripts/snapshot-outputs.sh build/keybake /tmp/before   # (on the old commit's build)
#   scripts/snapshot-outputs.sh build/keybake /tmp/after
#   diff <(cut -c1-64,66- /tmp/before.sha256) <(cut -c1-64,66- /tmp/after.sha256)
# Error messages may differ (they are kept in OUTDIR/stderr.txt, exit codes in rcs.txt).
set -uo pipefail
[ $# -eq 2 ] || { echo "usage: $0 KEYBAKE OUTDIR" >&2; exit 2; }
kb=$(realpath "$1"); out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
make_sample="$(dirname "$kb")/keybake-make-sample"
[ -x "$make_sample" ] || { echo "$0: needs $make_sample beside the binary" >&2; exit 2; }
rm -rf "$out" "$out.sha256"; mkdir -p "$out/poses"
out=$(realpath "$out")
"$make_sample" "$out/poses/walk" --motion walk --keyframes 6 --vertices 3000 --z-up >/dev/null
"$make_sample" "$out/poses/plain" --keyframes 5 --no-colors >/dev/null
W=$root/samples/wave
run() { "$kb" "$@" -q >/dev/null 2>>"$out/stderr.txt"; echo "rc=$? $*" >>"$out/rcs.txt"; }
for s in bezier2 bezier2-through bezier linear catmull-rom bspline; do
  run bake "$W" -o "$out/$s.glb" --scheme $s
  run bake "$W" -o "$out/$s.gltf" --scheme $s
  run bake "$W" -o "$out/${s}_exact.glb" --scheme $s --gltf-curve exact
  run bake "$W" -o "$out/$s/f_%04d.ply" --scheme $s
  run bake "$W" -o "$out/$s.pc2" --scheme $s
done
run bake "$W" -o "$out/ascii/f_%03d.ply" --ascii
run bake "$W" -o "$out/off/f_%d.off"
run bake "$W" -o "$out/obj/f_%04d.obj"
run bake "$W" -o "$out/sparse_on.glb" --sparse on
run bake "$W" -o "$out/sparse_off.glb" --sparse off
run bake "$W" -o "$out/compress.glb" --compress
run bake "$W" -o "$out/upz.glb" --up z
run bake "$W" -o "$out/range/f_%04d.ply" --fps 60 --frames 5:40 \
  --times 0,0.1,0.3,0.4,0.5,0.7,0.9,1.0,1.2,1.3,1.5
run bake "$out/poses/walk" -o "$out/walk.glb" --up z --scheme catmull-rom
run bake "$out/poses/walk" -o "$out/walk/f_%04d.obj"
run bake "$out/poses/plain" -o "$out/plain/f_%04d.ply"
run bake "$out/poses/plain" -o "$out/plain.gltf" --compress
if "$kb" render --help >/dev/null 2>&1; then  # the renderer is built
  run render "$W" -o "$out/png/f_%04d.png" --width 160 --height 120 --frames 0:12
  run render "$W" -o "$out/anim.gif" --width 160 --height 120 --fps 10
  run render "$W" -o "$out/turn/t_%03d.png" --turntable 8 --pose 5 --width 160 --height 120 \
    --background transparent
  run render "$W" -o "$out/turnanim/t_%03d.png" --turntable 8 --animate --width 128 --height 96
  run render "$W" -o "$out/still.png" --time 0.7 --width 160 --height 120
  run render "$W" -o "$out/stillpose.png" --pose 3 --width 160 --height 120 --shading flat \
    --wireframe
  run render "$W" --contact-sheet "$out/sheet.png"
  run render "$out/poses/walk" -o "$out/walkpng/f_%02d.png" --up z --width 96 --height 96 \
    --scheme linear --frames :9
fi
(cd "$out" && find . -type f ! -name stderr.txt ! -name rcs.txt ! -path './poses/*' | sort |
  xargs sha256sum) >"$out.sha256"
echo "$(wc -l <"$out.sha256") files -> $out.sha256"
