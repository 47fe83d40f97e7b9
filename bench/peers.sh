#!/usr/bin/env bash
# Runs the same work through keybake and through the peers a user would otherwise pick, and
# prints keybake's wall time, the peer's and the ratio (peer / keybake) for each:
#
#   * glTF bake of 11 poses: `keybake bake POSES -o anim.glb` against Blender's headless
#     shape-key -> glTF export of the same poses (bench/blender_shape_keys.py).
#     Target at 200k vertices (docs/performance.md#targets): ratio >= 20.
#   * one 1280x720 frame: `keybake render POSES -o f_%04d.png --frames 0:1` against a
#     Blender Workbench render of the pose (bench/blender_render.py) and against f3d
#     rendering the pose file under Xvfb (`xvfb-run -a f3d --output=...`).
#   * per rendered frame of an animation, 1280x720, start-up left out: keybake's
#     (time of 31 frames - time of 1 frame) / 30 against Blender Workbench's frames 2..4 of
#     a shape-key animation (timed inside Blender). Target (docs/performance.md#targets):
#     ratio >= 20.
#
# Every time is the wall clock of the whole process, as a user runs it (start-up, reading
# the PLY files, writing the output), the median of 3 runs (1 with --quick).
#
#   bench/peers.sh [--quick] [--runs N] [--sizes 20000,200000] [--keep DIR] [--validate]
#
#   --quick      20k vertices only, 1 run each
#   --runs N     runs per timing (median reported; default 3, --quick 1)
#   --sizes L    comma-separated vertex counts (default 20000,200000; --quick 20000)
#   --keep DIR   work in DIR and leave the poses and outputs there (default: a temp dir,
#                removed at exit)
#   --validate   also run scripts/validate-gltf.sh on both glTF files (only when
#                gltf-validator is already installed; this script installs nothing)
#
# Environment: KEYBAKE (default build/keybake of this checkout), KEYBAKE_RENDER (the binary
# with `render`, default $KEYBAKE), KEYBAKE_MAKE_SAMPLE (default keybake-make-sample next to
# $KEYBAKE), BLENDER (default blender), F3D (default f3d).
#
# The peers are Debian 12 packages (Blender 3.4, f3d 1.3):
#   apt-get install blender python3-numpy f3d xvfb xauth
# (Debian's Blender needs python3-numpy for its glTF exporter but does not depend on it.)
# A missing peer is reported and skipped; the script still exits 0. It exits non-zero only
# when keybake itself is missing or a keybake run fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench_dir="$root/bench"

quick=0
runs=""
sizes=""
keep=""
validate=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --sizes) sizes="${2:?--sizes needs a list}"; shift 2 ;;
    --keep) keep="${2:?--keep needs a directory}"; shift 2 ;;
    --validate) validate=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "peers.sh: unknown argument: $1 (see --help)" >&2; exit 2 ;;
  esac
done
if [ -z "$runs" ]; then runs=$([ $quick = 1 ] && echo 1 || echo 3); fi
if [ -z "$sizes" ]; then sizes=$([ $quick = 1 ] && echo 20000 || echo 20000,200000); fi
case "$runs" in ''|*[!0-9]*|0) echo "peers.sh: --runs must be a positive integer" >&2; exit 2 ;; esac

abspath() { case "$1" in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
keybake="$(abspath "${KEYBAKE:-$root/build/keybake}")"
keybake_render="$(abspath "${KEYBAKE_RENDER:-$keybake}")"
make_sample="$(abspath "${KEYBAKE_MAKE_SAMPLE:-$(dirname "$keybake")/keybake-make-sample}")"
blender="${BLENDER:-blender}"
f3d="${F3D:-f3d}"
keyframes=11

if ! "$keybake" bake --help >/dev/null 2>&1; then
  echo "peers.sh: $keybake does not run 'bake' (build it, or set KEYBAKE)" >&2
  exit 1
fi
if [ ! -x "$make_sample" ]; then
  echo "peers.sh: $make_sample not found (build keybake-make-sample, or set KEYBAKE_MAKE_SAMPLE)" >&2
  exit 1
fi

if [ -n "$keep" ]; then
  mkdir -p "$keep"
  work="$(cd "$keep" && pwd)"
else
  work="$(mktemp -d "${TMPDIR:-/tmp}/keybake-peers.XXXXXX")"
  trap 'rm -rf "$work"' EXIT
fi

# --- which peers are here -------------------------------------------------------------
have_blender=0; have_f3d=0; have_render=0; have_xvfb=0
notes=()
if command -v "$blender" >/dev/null 2>&1; then
  have_blender=1
  blender_version="$("$blender" --version 2>/dev/null | head -n 1 || true)"
else
  notes+=("blender: not installed (apt-get install blender python3-numpy) — skipped")
fi
if command -v xvfb-run >/dev/null 2>&1; then have_xvfb=1; fi
if command -v "$f3d" >/dev/null 2>&1; then
  if [ $have_xvfb = 1 ]; then
    have_f3d=1
    f3d_version="$("$f3d" --version 2>/dev/null | head -n 1 || true)"
  else
    notes+=("f3d: xvfb-run not installed (apt-get install xvfb xauth) — skipped")
  fi
else
  notes+=("f3d: not installed (apt-get install f3d xvfb xauth) — skipped")
fi
if "$keybake_render" render --help >/dev/null 2>&1; then
  have_render=1
else
  notes+=("skipped: keybake render not built ($keybake_render has no 'render'; set KEYBAKE_RENDER)")
fi

# --- timing ---------------------------------------------------------------------------
now() { date +%s.%N; }

# time_median LOG CMD...: runs CMD $runs times (stdout+stderr to LOG), prints the median
# wall time in seconds; returns 1 (printing nothing) when any run fails.
time_median() {
  local log="$1"; shift
  local times=() i t0 t1
  for ((i = 0; i < runs; i++)); do
    t0=$(now)
    if ! "$@" >"$log" 2>&1; then
      return 1
    fi
    t1=$(now)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{ v[NR] = $1 }
    END { if (NR % 2) printf "%.3f", v[(NR + 1) / 2]; else printf "%.3f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

fail_note() {  # fail_note WHAT LOG
  notes+=("$1: failed — last lines of its output:")
  while IFS= read -r line; do notes+=("    $line"); done < <(tail -n 8 "$2")
}

rows=()
add_row() {  # add_row WHAT KEYBAKE_S PEER PEER_S [TARGET_RATIO]
  local ratio="n/a" target=""
  [ -n "${5:-}" ] && target=">= ${5}x (docs/performance.md#targets)"
  if [[ "$2" =~ ^[0-9.]+$ && "$4" =~ ^[0-9.]+$ ]]; then
    ratio=$(awk -v k="$2" -v p="$4" 'BEGIN { if (k > 0) printf "%.1fx", p / k; else print "n/a" }')
    if [ -n "${5:-}" ] && [ "$ratio" != "n/a" ]; then
      target+=$(awk -v k="$2" -v p="$4" -v t="$5" 'BEGIN { print (p / k >= t ? ": met" : ": NOT met") }')
    fi
  fi
  rows+=("$1|$2|$3|$4|$ratio|$target")
}

# --- the runs -------------------------------------------------------------------------
IFS=, read -r -a size_list <<<"$sizes"
for m in "${size_list[@]}"; do
  case "$m" in ''|*[!0-9]*) echo "peers.sh: bad size '$m'" >&2; exit 2 ;; esac
  label="$((m / 1000))k"
  poses="$work/poses_$label"
  out="$work/out_$label"
  rm -rf "$poses" "$out"
  mkdir -p "$out"
  # Blender-style poses (Z up, facing -Y), as a Blender user exports them.
  "$make_sample" "$poses" --vertices "$m" --keyframes "$keyframes" --z-up >"$out/make-sample.log" 2>&1 \
    || { cat "$out/make-sample.log" >&2; exit 1; }
  pose_files=()
  for ((k = 1; k <= keyframes; k++)); do pose_files+=("$(printf '%s/wave_%02d.ply' "$poses" "$k")"); done
  nv=$(awk '/^element vertex/ { print $3; exit }' "${pose_files[0]}")
  echo "poses: $keyframes x $nv vertices ($label) in $poses" >&2

  # glTF bake
  what="glTF bake, $keyframes poses x $label"
  target=$([ "$m" -ge 200000 ] && echo 20 || echo "")
  echo "timing: $what — keybake" >&2
  if ! kb=$(time_median "$out/keybake-bake.log" "$keybake" bake "$poses" -o "$out/keybake.glb" --up z -q); then
    cat "$out/keybake-bake.log" >&2; echo "peers.sh: keybake bake failed" >&2; exit 1
  fi
  if [ $have_blender = 1 ]; then
    echo "timing: $what — blender" >&2
    if bl=$(time_median "$out/blender-bake.log" "$blender" -b --factory-startup \
              --python "$bench_dir/blender_shape_keys.py" -- "$out/blender.glb" "${pose_files[@]}"); then
      size=$(stat -c %s "$out/blender.glb" 2>/dev/null || echo 0)
      min=$((12 * nv * (keyframes - 1)))  # at least the dense position deltas
      if [ "$size" -lt "$min" ]; then
        notes+=("blender glb ($label): only $size bytes, expected >= $min — the export looks incomplete")
      else
        notes+=("blender glb ($label): $size bytes; keybake glb: $(stat -c %s "$out/keybake.glb") bytes")
      fi
      phases=$(grep -m1 '^blender_shape_keys:' "$out/blender-bake.log" || true)
      [ -n "$phases" ] && notes+=("  $phases")
      add_row "$what" "$kb" "Blender shape keys -> glTF" "$bl" "$target"
    else
      fail_note "Blender shape-key export ($label)" "$out/blender-bake.log"
      grep -q "No module named 'numpy'" "$out/blender-bake.log" \
        && notes+=("    (Blender's glTF exporter needs numpy: apt-get install python3-numpy)")
      add_row "$what" "$kb" "Blender shape keys -> glTF" "failed" "$target"
    fi
    if [ $validate = 1 ]; then
      prefix="${KEYBAKE_NODE_PREFIX:-$root/build}"
      if [ -f "$prefix/node_modules/gltf-validator/package.json" ] && command -v node >/dev/null; then
        for f in "$out/keybake.glb" "$out/blender.glb"; do
          [ -f "$f" ] || continue
          if KEYBAKE_NODE_PREFIX="$prefix" "$root/scripts/validate-gltf.sh" "$f" >"$out/validate.log" 2>&1; then
            notes+=("validate-gltf $(basename "$f") ($label): 0 errors, 0 warnings")
          else
            notes+=("validate-gltf $(basename "$f") ($label): not clean — $(grep -m1 -iE 'error|warning' "$out/validate.log" || tail -n 1 "$out/validate.log")")
          fi
        done
      else
        notes+=("--validate: gltf-validator not installed in $prefix/node_modules — skipped")
      fi
    fi
  else
    add_row "$what" "$kb" "Blender shape keys -> glTF" "not installed" "$target"
  fi

  # One rendered frame
  what="render 1 frame 1280x720, $label"
  kr=""
  if [ $have_render = 1 ]; then
    echo "timing: $what — keybake" >&2
    if ! kr=$(time_median "$out/keybake-render.log" "$keybake_render" render "$poses" \
                -o "$out/kb_%04d.png" --frames 0:1 --width 1280 --height 720 --up z -q); then
      cat "$out/keybake-render.log" >&2; echo "peers.sh: keybake render failed" >&2; exit 1
    fi
  else
    kr="not built"
  fi
  if [ $have_blender = 1 ]; then
    echo "timing: $what — blender workbench" >&2
    # Workbench draws through OpenGL. Blender 3.4 finds a context headless on most
    # machines; where it cannot, the run fails and is retried under Xvfb.
    blender_render=("$blender" -b --factory-startup --python "$bench_dir/blender_render.py" --
                    "$out/blender.png" "${pose_files[0]}" --width 1280 --height 720 --up z)
    peer="Blender Workbench"
    rm -f "$out/blender.png"
    if ! br=$(time_median "$out/blender-render.log" "${blender_render[@]}") || [ ! -s "$out/blender.png" ]; then
      br=""
      if [ $have_xvfb = 1 ]; then
        peer="Blender Workbench (xvfb-run)"
        br=$(time_median "$out/blender-render.log" xvfb-run -a "${blender_render[@]}") || br=""
        [ -s "$out/blender.png" ] || br=""
      fi
    fi
    if [ -n "$br" ]; then
      add_row "$what" "$kr" "$peer" "$br" ""
    else
      fail_note "Blender Workbench render ($label)" "$out/blender-render.log"
      add_row "$what" "$kr" "$peer" "failed" ""
    fi
  else
    add_row "$what" "$kr" "Blender Workbench" "not installed" ""
  fi
  if [ $have_f3d = 1 ]; then
    echo "timing: $what — f3d" >&2
    if fr=$(time_median "$out/f3d.log" xvfb-run -a "$f3d" --output="$out/f3d.png" \
              --resolution=1280,720 --up=+Z "${pose_files[0]}") && [ -s "$out/f3d.png" ]; then
      add_row "$what" "$kr" "f3d (xvfb-run)" "$fr" ""
    else
      fail_note "f3d render ($label)" "$out/f3d.log"
      add_row "$what" "$kr" "f3d (xvfb-run)" "failed" ""
    fi
  else
    add_row "$what" "$kr" "f3d (xvfb-run)" "not installed" ""
  fi

  # Per rendered frame of an animation, start-up left out: keybake's (T(1 + F frames) -
  # T(1 frame)) / F from outside; Blender's frames 2..N of a shape-key animation, timed
  # inside Blender by blender_render.py.
  what="render per frame 1280x720, $label"
  target=$([ "$m" -ge 20000 ] && echo 20 || echo "")
  kf=""
  if [ $have_render = 1 ] && [[ "$kr" =~ ^[0-9.]+$ ]]; then
    frames=30
    echo "timing: $what — keybake ($((frames + 1)) frames)" >&2
    if ! kn=$(time_median "$out/keybake-anim.log" "$keybake_render" render "$poses" \
                -o "$out/kb_anim_%04d.png" --frames "0:$((frames + 1))" --width 1280 --height 720 --up z -q); then
      cat "$out/keybake-anim.log" >&2; echo "peers.sh: keybake render failed" >&2; exit 1
    fi
    kf=$(awk -v a="$kr" -v b="$kn" -v f="$frames" 'BEGIN { printf "%.4f", (b - a) / f }')
    notes+=("keybake render ($label): 1 frame ${kr} s, $((frames + 1)) frames ${kn} s -> ${kf} s per frame")
  fi
  if [ $have_blender = 1 ] && [ -s "$out/blender.png" ]; then
    echo "timing: $what — blender workbench (4 frames)" >&2
    anim=("$blender" -b --factory-startup --python "$bench_dir/blender_render.py" --
          "$out/blender_anim.png" "${pose_files[0]}" "${pose_files[$((keyframes / 2))]}" --frames 4
          --width 1280 --height 720 --up z)
    [ "$peer" = "Blender Workbench (xvfb-run)" ] && anim=(xvfb-run -a "${anim[@]}")
    bf=""
    if time_median "$out/blender-anim.log" "${anim[@]}" >/dev/null; then
      bf=$(sed -n 's/.*per frame \([0-9.]*\) s.*/\1/p' "$out/blender-anim.log" | tail -n 1)
    fi
    if [ -n "$bf" ]; then
      add_row "$what" "${kf:-n/a}" "$peer, frames 2..4" "$bf" "$target"
    else
      fail_note "Blender Workbench animation ($label)" "$out/blender-anim.log"
    fi
  fi
done

if [ $have_xvfb = 1 ] && { [ $have_f3d = 1 ] || [ $have_blender = 1 ]; }; then
  if xo=$(time_median "$work/xvfb.log" xvfb-run -a true); then
    notes+=("xvfb-run -a true alone (the display's start-up inside the Xvfb rows): ${xo} s")
  fi
fi

# --- the table ------------------------------------------------------------------------
echo
echo "keybake: $keybake$([ "$keybake_render" != "$keybake" ] && echo " (render: $keybake_render)")"
[ $have_blender = 1 ] && echo "blender: ${blender_version:-?}"
[ $have_f3d = 1 ] && echo "f3d:     ${f3d_version:-?}"
echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); wall clock of whole processes, median of $runs run(s)"
echo
table_row() { printf '%-34s %10s  %-30s %12s %8s  %s\n' "$@"; }
table_row "what" "keybake s" "peer" "peer s" "ratio" "target"
table_row "----" "---------" "----" "------" "-----" "------"
for row in "${rows[@]}"; do
  IFS='|' read -r w k p ps r t <<<"$row"
  table_row "$w" "$k" "$p" "$ps" "$r" "$t"
done
if [ ${#notes[@]} -gt 0 ]; then
  echo
  printf '%s\n' "${notes[@]}"
fi
exit 0
