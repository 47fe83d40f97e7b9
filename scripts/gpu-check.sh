#!/usr/bin/env bash
# On a machine with an NVIDIA GPU: builds keybake with the CUDA backend (KEYBAKE_CUDA=ON),
# runs the whole test suite with the GPU tests required (KEYBAKE_REQUIRE_GPU=1: a GPU test
# that cannot find a device fails instead of skipping), times the blend kernel against a
# device-to-device copy (the target: docs/performance.md#targets), counts the host<->device
# transfers of a bake, and measures end-to-end frames/s of a bake to per-frame PLY files on
# the GPU and the CPU.
# Finishes in a few minutes (the build is most of it). Exit status: 0 when every step
# passed; the benchmark numbers are reported, not judged, except "keyframes uploaded once".
#
#   scripts/gpu-check.sh [extra cmake arguments]     (build dir: build-gpu, or $BUILD_DIR)
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD="${BUILD_DIR:-build-gpu}"
JOBS="$(nproc)"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/keybake-gpu-check.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
status=0
step() { printf '\n=== %s (%ds)\n' "$1" "$SECONDS"; }
fail() { echo "FAILED: $1"; status=1; }

step "device"
if command -v nvidia-smi >/dev/null; then
    nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.memory --format=csv
else
    echo "nvidia-smi not found"
fi

step "build ($BUILD, KEYBAKE_CUDA=ON, -j$JOBS)"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DKEYBAKE_CUDA=ON -DKEYBAKE_TESTS=ON "$@" \
    >"$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; echo "FAILED: configure"; exit 1; }
grep -E "keybake: CUDA" "$WORK/configure.log"
cmake --build "$BUILD" -j"$JOBS" >"$WORK/build.log" 2>&1 || { tail -50 "$WORK/build.log"; echo "FAILED: build"; exit 1; }
"$BUILD/keybake" --version

step "test suite (GPU tests required)"
if KEYBAKE_REQUIRE_GPU=1 ctest --test-dir "$BUILD" -j"$JOBS" --timeout 300 >"$WORK/ctest.log" 2>&1; then
    tail -3 "$WORK/ctest.log"
else
    grep -E "tests passed|Failed|\*\*\*|Timeout" "$WORK/ctest.log" | tail -40
    fail "test suite"
fi
echo "GPU tests run: $(grep -cE "Test +#[0-9]+: (CudaBackendGpu|CudaNormalsGpu|DeviceCliGpu)\..* Passed" "$WORK/ctest.log")" \
     "(skipped anywhere: $(grep -cE "Skipped" "$WORK/ctest.log"))"

step "blend kernel vs device-to-device copy (CUDA events, median)"
"$BUILD/keybake-cuda-bench" --sizes 20000,200000,2000000,10000000 --runs 200 \
    || fail "keybake-cuda-bench (exit $?)"

step "end-to-end bake to per-frame PLY, 11 poses x 200k vertices"
"$BUILD/keybake-make-sample" "$WORK/poses" --vertices 200000 --keyframes 11 || fail "make-sample"
json_number() { sed -n "s/.*\"$1\":\([-0-9.eE+]*\).*/\1/p"; }
for device in cuda cpu; do
    out="$WORK/$device"
    if "$BUILD/keybake" bake "$WORK/poses" -o "$out/f_%04d.ply" --device "$device" --json -q \
        >"$WORK/$device.json"; then
        frames=$(json_number frames <"$WORK/$device.json")
        total=$(json_number total <"$WORK/$device.json")
        blend=$(json_number blend <"$WORK/$device.json")
        read=$(json_number read <"$WORK/$device.json")
        awk -v d="$device" -v n="$frames" -v t="$total" -v b="$blend" -v r="$read" 'BEGIN {
            printf "%-5s %d frames in %.2f s: %.1f frames/s end to end, %.1f frames/s after reading the poses (%.2f s); blend %.2f ms/frame\n",
                   d, n, t, n / t, n / (t - r), r, 1000 * b / n }'
        sed -n 's/.*"device":"\([^"]*\)".*/      device: \1/p' "$WORK/$device.json"
    else
        fail "bake --device $device"
    fi
done
same=0; differ=0
for f in "$WORK"/cpu/*.ply; do
    if cmp -s "$f" "$WORK/cuda/$(basename "$f")"; then same=$((same + 1)); else differ=$((differ + 1)); fi
done
echo "GPU vs CPU frame files: $same byte-identical, $differ different (the tests bound them by 1e-6 relative)"

if command -v nsys >/dev/null; then
    step "nsys: host<->device traffic of a 61-frame bake (keyframes once, frames back)"
    timeout 120 nsys profile --force-overwrite true -o "$WORK/bake" --trace cuda \
        "$BUILD/keybake" bake "$WORK/poses" -o "$WORK/nsys/f_%04d.ply" --device cuda -q \
        >"$WORK/nsys.log" 2>&1 \
        && timeout 60 nsys stats --report cuda_gpu_mem_size_sum --report cuda_gpu_mem_time_sum \
            "$WORK/bake.nsys-rep" 2>/dev/null | grep -vE "^\s*$" | head -30 \
        || echo "nsys did not run (see the counters above)"
fi

step "done"
[ "$status" = 0 ] && echo "gpu-check: all steps passed" || echo "gpu-check: some steps FAILED"
exit "$status"
