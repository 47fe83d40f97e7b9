#!/bin/bash
#SBATCH --job-name=keybake
#SBATCH --array=0-9            # 10 slices (SLICES=10)
#SBATCH --cpus-per-task=4
# docs/farm.md's Slurm job array: one bake cut into SLICES equal --frames slices; array
# element SLURM_ARRAY_TASK_ID bakes slice number SLURM_ARRAY_TASK_ID with --threads
# SLURM_CPUS_PER_TASK. Together they write exactly the files one run would have.
# Everything comes from the environment (sbatch exports the submitting shell's):
#   KEYBAKE        the keybake binary (default: keybake on the PATH)
#   POSES          the poses: a directory (or one file, or @list.txt)
#   OUT            the frame pattern, e.g. /shared/out/frame_%05d.ply
#   FPS            frames per second
#   N              total_frames (keybake bake POSES -o OUT --fps FPS --dry-run --json)
#   SLICES         how many slices N is cut into (default 10, as --array=0-9 above); the
#                  array must be 0-(SLICES-1), or a part of it to re-run some slices
#   KEYBAKE_FLAGS  more bake flags, e.g. --skip-existing to resume cancelled slices
# For example, 4 slices of one CPU each:
#   N=$(keybake bake poses/ -o out/frame_%05d.ply --fps 1200 --dry-run --json | jq .total_frames)
#   POSES=poses/ OUT=out/frame_%05d.ply FPS=1200 N=$N SLICES=4 \
#     sbatch --wait --array=0-3 --cpus-per-task=1 scripts/farm-array.sbatch
# Resume slice 2 after it was cancelled (the frames it wrote are kept):
#   ... SLICES=4 KEYBAKE_FLAGS=--skip-existing sbatch --wait --array=2 --cpus-per-task=1 ...
set -euo pipefail
: "${POSES:?set POSES (the pose directory)}" "${OUT:?set OUT (the frame pattern)}"
: "${FPS:?set FPS}" "${N:?set N (total_frames)}" "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array}"
SLICES=${SLICES:-10}
if [ "$SLURM_ARRAY_TASK_ID" -ge "$SLICES" ]; then
  echo "farm-array: task $SLURM_ARRAY_TASK_ID is past the last slice ($SLICES slices: --array=0-$((SLICES - 1)))" >&2
  exit 2
fi
PER=$(( (N + SLICES - 1) / SLICES ))
A=$(( SLURM_ARRAY_TASK_ID * PER ))
# exec: scancel's SIGTERM reaches keybake itself, which keeps only complete frames (exit 143).
# shellcheck disable=SC2086  # KEYBAKE_FLAGS: one flag per word
exec "${KEYBAKE:-keybake}" bake "$POSES" -o "$OUT" --fps "$FPS" \
    --frames "$A:$((A + PER))" --threads "${SLURM_CPUS_PER_TASK:-1}" -q ${KEYBAKE_FLAGS:-}
