#!/usr/bin/env bash
# SlurmFarm.ArrayCancelResume: docs/farm.md's job array (scripts/farm-array.sbatch) on a real
# single-node Slurm (scripts/slurm-local.sh), checked against one whole bake byte for byte:
#   1. a generated pose set baked whole in one run: the reference
#   2. the array (SLICES slices, one CPU each) with sbatch --wait: every frame as the reference
#   3. again, one element scancel'ed while it runs (squeue: RUNNING, some of its frames
#      written): it leaves complete frames only (each one as the reference, no temporary
#      file) and is incomplete; the others finish
#   4. that element alone again with KEYBAKE_FLAGS=--skip-existing: the frames it had kept
#      stay (same inodes), the missing ones are written, and all frames are the reference's
# Usage: slurm_farm_test.sh KEYBAKE KEYBAKE_MAKE_SAMPLE
# Exit status: 0 passed, 1 failed, 77 skipped (not root, Slurm/munge not installed or not
# starting here, or a sanitizer build: see below). KEYBAKE_FARM_KEEP=1 keeps the work
# directory. Takes 25-35 s on the 2-core development VM (more when its disk is busy).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 KEYBAKE KEYBAKE_MAKE_SAMPLE" >&2; exit 2; }
kb=$(realpath "$1")
make_sample=$(realpath "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
slurm_local=$root/scripts/slurm-local.sh
array_script=$root/scripts/farm-array.sbatch

VERTICES=2000   # 70 KB per frame; a frame costs mostly its fsync + rename (and its unlink)
KEYFRAMES=11    # 2 s at the default 0.2 s per interval
FPS=4000        # 8001 frames: a slice of 2001 took 1-2 s here, 2 at a time on 2 cores (4 s
                # when the disk was busy); frames cost most, more would slow the test only
SLICES=4
K=1             # the element that is cancelled and resumed (it starts at once, beside 0)

say() { echo "slurm-farm: $*"; }
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }
elapsed() { echo "$((SECONDS - t0)) s"; }
t0=$SECONDS

# The scheduler side does not change with the build, and keybake's SIGTERM, --frames and
# --skip-existing paths run under the sanitizers in tests/cli/output_safety_test.cpp already:
# under scripts/ci-hardening.sh's ASan build this test would only repeat the release build's
# run, 3x slower. KEYBAKE_FARM_SANITIZED=1 runs it anyway.
if grep -qa -m1 __asan_init "$kb" && [ "${KEYBAKE_FARM_SANITIZED:-0}" != 1 ]; then
  skip "sanitizer build of keybake: the release build's run covers this (KEYBAKE_FARM_SANITIZED=1 runs it)"
fi
[ "$(id -u)" -eq 0 ] || skip "not root: scripts/slurm-local.sh needs root to run slurmd"

work=$(mktemp -d "${TMPDIR:-/tmp}/keybake-farm.XXXXXX")
# One run directory per build tree (short: it holds the munge socket): a run killed before
# its trap ran leaves daemons that the next start there stops.
KEYBAKE_SLURM_DIR="/tmp/keybake-farm-slurm-$(printf %s "$PWD" | cksum | cut -d' ' -f1)"
export KEYBAKE_SLURM_DIR
slurm_started=0
sbatch_pid=""
stopped_pid=""
cleanup() {
  local rc=$?
  if [ -n "$stopped_pid" ]; then kill -CONT "$stopped_pid" 2>/dev/null || true; fi
  if [ -n "$sbatch_pid" ]; then kill "$sbatch_pid" 2>/dev/null || true; wait "$sbatch_pid" 2>/dev/null || true; fi
  if [ "$slurm_started" -eq 1 ]; then
    if ! "$slurm_local" stop >"$work/slurm-stop.log" 2>&1; then
      cat "$work/slurm-stop.log"
      echo "FAIL: scripts/slurm-local.sh stop"
      rc=1
    fi
  fi
  if [ "${KEYBAKE_FARM_KEEP:-0}" = 1 ]; then
    say "work directory kept: $work (Slurm's logs: $KEYBAKE_SLURM_DIR/log)"
  elif [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    rm -rf "$work/poses" "$work/ref" "$work/out"  # the frames (0.5 GB each); the logs stay
    say "logs kept in $work and $KEYBAKE_SLURM_DIR/log (KEYBAKE_FARM_KEEP=1 keeps the frames too)"
  else
    rm -rf "$work"
    if [ "$slurm_started" -eq 1 ] && [ "$rc" -eq 0 ]; then rm -rf "$KEYBAKE_SLURM_DIR"; fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
trap 'echo "FAIL: line $LINENO: \"$BASH_COMMAND\" exited $?"' ERR

poses=$work/poses
ref=$work/ref
out=$work/out
pattern=$out/frame_%05d.ply
mkdir -p "$work/logs"
frame() { printf "%s/frame_%05d.ply" "$1" "$2"; }
count_slice() {  # frames of element K's slice in the output
  local f n=0 path
  for ((f = KA; f < KB; f++)); do
    printf -v path "%s/frame_%05d.ply" "$out" "$f"
    [ -e "$path" ] && n=$((n + 1))
  done
  echo "$n"
}

# 1. The pose set and the whole bake in one run.
"$make_sample" "$poses" --vertices "$VERTICES" --keyframes "$KEYFRAMES" >/dev/null
N=$("$kb" bake "$poses" -o "$pattern" --fps "$FPS" --dry-run --json | grep -o '"total_frames":[0-9]*' | cut -d: -f2)
[ -n "$N" ] || fail "keybake bake --dry-run --json printed no total_frames"
PER=$(( (N + SLICES - 1) / SLICES ))
KA=$(( K * PER ))
KB=$(( KA + PER < N ? KA + PER : N ))
say "$N frames ($VERTICES vertices, $FPS fps), $SLICES slices of $PER; element $K bakes $KA:$KB"
s=$SECONDS
"$kb" bake "$poses" -o "$ref/frame_%05d.ply" --fps "$FPS" -q
[ "$(find "$ref" -name 'frame_*.ply' | wc -l)" -eq "$N" ] || fail "the reference bake did not write $N frames"
say "reference: one run, $((SECONDS - s)) s"

# 2. Slurm, and the array with sbatch --wait.
rc=0
env_line=$("$slurm_local" start 2>"$work/slurm-start.log") || rc=$?
if [ "$rc" -eq 77 ]; then
  cat "$work/slurm-start.log"
  skip "$(tail -n 1 "$work/slurm-start.log")"
fi
slurm_started=1
[ "$rc" -eq 0 ] || { cat "$work/slurm-start.log"; fail "slurm-local.sh start exited $rc"; }
[[ "$env_line" == "export SLURM_CONF="* ]] || fail "slurm-local.sh start printed '$env_line', not the SLURM_CONF line"
eval "$env_line"
pass "slurm-local.sh start: node localhost idle ($(elapsed))"

# submit ARRAY FLAGS: the documented array with sbatch --wait, one CPU per element; run it in
# a subshell: it execs sbatch (stdbuf -oL: the job id is printed at once, not at the end).
submit() {
  export KEYBAKE="$kb" POSES="$poses" OUT="$pattern" FPS="$FPS" N="$N" SLICES="$SLICES" \
    KEYBAKE_FLAGS="$2"
  exec stdbuf -oL sbatch --wait --array="$1" --cpus-per-task=1 \
    --output="$work/logs/%A_%a.out" "$array_script"
}

# compare WHAT: the output directory holds the reference's files, byte for byte.
compare() {
  if diff -r "$ref" "$out" >"$work/diff.txt" 2>&1; then
    pass "$1: all $N frames identical to the one-run bake (diff -r)"
  else
    head -n 20 "$work/diff.txt"
    fail "$1: the frames differ from the one-run bake ($(wc -l <"$work/diff.txt") lines of diff -r)"
  fi
}

s=$SECONDS
rc=0
(submit "0-$((SLICES - 1))" "") >"$work/sbatch1.out" 2>&1 || rc=$?
cat "$work/sbatch1.out"
[ "$rc" -eq 0 ] || { cat "$work"/logs/*; fail "sbatch --wait --array=0-$((SLICES - 1)) exited $rc"; }
pass "sbatch --wait --array=0-$((SLICES - 1)): exit 0 in $((SECONDS - s)) s"
compare "array"
# How long one slice took: its first frame's mtime to its last's.
ms=$(( ($(date -r "$(frame "$out" $((PER - 1)))" +%s%N) - $(date -r "$(frame "$out" 0)" +%s%N)) / 1000000 ))
say "slice 0 (frames 0:$PER, one CPU, beside slice 1) took $((ms / 1000)).$((ms % 1000 / 100)) s"

# 3. Again, and element K cancelled while it runs.
s=$SECONDS
rm -rf "$out" "$work"/logs/*
say "output cleared ($((SECONDS - s)) s)"
s=$SECONDS
(submit "0-$((SLICES - 1))" "") >"$work/sbatch2.out" 2>&1 &
sbatch_pid=$!
job=""
for ((i = 0; i < 200; i++)); do
  job=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$work/sbatch2.out")
  [ -n "$job" ] && break
  kill -0 "$sbatch_pid" 2>/dev/null || { cat "$work/sbatch2.out"; fail "sbatch exited before printing the job id"; }
  sleep 0.1
done
[ -n "$job" ] || fail "no job id from sbatch after 20 s"
cat "$work/sbatch2.out"
# Element K's first frame there: its keybake (the array script execs it) is found and held
# with SIGSTOP where it is, mid-slice however fast this machine bakes, so the cancel below
# always lands while the element runs (scancel sends SIGCONT before SIGTERM, as to any
# stopped job). Slurm must see it RUNNING, and only some of its frames may be there.
printf -v first "%s/frame_%05d.ply" "$out" "$KA"
for ((i = 0; i < 3000; i++)); do
  [ -e "$first" ] && break
  kill -0 "$sbatch_pid" 2>/dev/null || { cat "$work/sbatch2.out"; fail "sbatch --wait ended before element $K wrote a frame"; }
  sleep 0.02
done
[ -e "$first" ] || fail "element ${job}_$K wrote no frame in 60 s"
kpid=""
for ((i = 0; i < 50 && ${#kpid} == 0; i++)); do
  for p in /proc/[0-9]*; do
    comm=""
    read -r comm <"$p/comm" 2>/dev/null || continue
    [ "$comm" = keybake ] || continue
    # this cluster's (another one here numbers its jobs from 1 too), this job's, element K's
    grep -qzxF "SLURM_CONF=$SLURM_CONF" "$p/environ" 2>/dev/null || continue
    grep -qzx "SLURM_ARRAY_JOB_ID=$job" "$p/environ" 2>/dev/null || continue
    grep -qzx "SLURM_ARRAY_TASK_ID=$K" "$p/environ" 2>/dev/null || continue
    kpid=${p#/proc/}
    kill -STOP "$kpid"
    stopped_pid=$kpid
    break
  done
  [ -n "$kpid" ] || sleep 0.02
done
[ -n "$kpid" ] || fail "element ${job}_$K wrote frames but no keybake process of it was found"
state=$(squeue -h -j "${job}_$K" -o %T)
[ "$state" = RUNNING ] || fail "squeue says element ${job}_$K is '$state', not RUNNING"
before=$(count_slice)
{ [ "$before" -gt 0 ] && [ "$before" -lt $((KB - KA)) ]; } ||
  fail "element $K had $before of its $((KB - KA)) frames when held: expected some, not all"
squeue
scancel "${job}_$K"
stopped_pid=""
pass "scancel ${job}_$K while RUNNING with $before of its $((KB - KA)) frames written ($(elapsed))"
# Until its keybake is gone (KillWait would SIGKILL it after 15 s).
for ((i = 0; i < 400; i++)); do
  kill -0 "$kpid" 2>/dev/null || break
  sleep 0.05
done
! kill -0 "$kpid" 2>/dev/null || fail "the cancelled element's keybake ($kpid) still runs 20 s after scancel"
rc=0
wait "$sbatch_pid" || rc=$?
sbatch_pid=""
# sbatch's exit code: 143 (keybake's, for SIGTERM) when element K's record was still in
# slurmctld at the end, else 0 (Slurm drops a finished element's record MinJobAge = 5 s after
# it ends: scripts/slurm-local.sh), so it is reported, not judged; the element's log is.
case "$rc" in 0 | 143) ;; *) fail "sbatch --wait exited $rc (0 or 143 expected)" ;; esac
pass "the array ended: sbatch --wait exit $rc, $((SECONDS - s)) s"
klog=$work/logs/${job}_$K.out
sed 's/^/  | /' "$klog"
grep -q "^slurmstepd.*: \*\*\* JOB [0-9]* ON localhost CANCELLED AT " "$klog" ||
  fail "element $K's log does not say Slurm cancelled it"
grep -q "Interrupted (SIGTERM)" "$klog" || fail "element $K's keybake does not say it was interrupted by SIGTERM"
for ((e = 0; e < SLICES; e++)); do
  [ "$e" -eq "$K" ] && continue
  [ ! -s "$work/logs/${job}_$e.out" ] || { cat "$work/logs/${job}_$e.out"; fail "element $e wrote to its log"; }
done

temps=$(find "$out" -name '.*.kbtmp-*' | head -n 5)
[ -z "$temps" ] || fail "temporary files left: $temps"
kept=$(count_slice)
{ [ "$kept" -gt 0 ] && [ "$kept" -lt $((KB - KA)) ]; } ||
  fail "element $K kept $kept of its $((KB - KA)) frames: expected some, not all"
# Every file there is complete: the reference's bytes. Only frames of slice K are missing.
diff -rq "$ref" "$out" >"$work/diff.txt" 2>&1 || true
bad=0
while read -r line; do
  if [[ "$line" == "Only in $ref: frame_"*".ply" ]]; then
    f=${line#"Only in $ref: frame_"}
    f=$((10#${f%.ply}))
    [ "$f" -ge "$KA" ] && [ "$f" -lt "$KB" ] && continue
  fi
  echo "  $line"
  bad=$((bad + 1))
done <"$work/diff.txt"
[ "$bad" -eq 0 ] || fail "after the cancel: $bad files differ, are extra, or are missing outside slice $K"
pass "cancelled element $K: $kept of $((KB - KA)) frames kept, all complete (as the reference), no temporary file; the other $((SLICES - 1)) elements complete"

# 4. Element K alone, resumed.
find "$out" -name 'frame_*.ply' -printf '%i %p\n' | while read -r inode path; do
  f=${path##*/frame_}
  f=$((10#${f%.ply}))
  if [ "$f" -ge "$KA" ] && [ "$f" -lt "$KB" ]; then echo "$inode $path"; fi
done >"$work/kept-inodes.txt"
[ "$(wc -l <"$work/kept-inodes.txt")" -eq "$kept" ] || fail "kept-inodes.txt does not list the $kept kept frames"
s=$SECONDS
rc=0
(submit "$K" "--skip-existing") >"$work/sbatch3.out" 2>&1 || rc=$?
cat "$work/sbatch3.out"
[ "$rc" -eq 0 ] || { cat "$work"/logs/*; fail "sbatch --wait --array=$K (--skip-existing) exited $rc"; }
pass "sbatch --wait --array=$K with KEYBAKE_FLAGS=--skip-existing: exit 0 in $((SECONDS - s)) s"
while read -r inode path; do
  [ "$(stat -c %i "$path")" = "$inode" ] || fail "$path was rewritten (--skip-existing keeps the frames there)"
done <"$work/kept-inodes.txt"
pass "the $kept frames element $K had kept were kept, not rewritten (same inodes)"
compare "after the resume"

echo "PASS: SlurmFarm.ArrayCancelResume ($(elapsed))"
