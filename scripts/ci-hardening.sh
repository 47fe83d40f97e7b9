#!/usr/bin/env bash
# Hardening checks (docs/reliability.md), each in its own build directory:
#   werror  the whole project with -DKEYBAKE_WERROR=ON                      (build-werror)
#   asan    the project with ASan + UBSan, then the full ctest suite under it (build-asan)
#   fuzz    the libFuzzer targets, KEYBAKE_FUZZ_SECONDS (default 60) each    (build-fuzz)
# Usage: scripts/ci-hardening.sh [werror] [asan] [fuzz]    (no argument: all three)
# Any warning, sanitizer report, failed test or fuzzer finding fails the script. Findings
# are saved as build-fuzz/findings/<target>-crash-<sha1> (and the like): copy one into
# tests/fuzz/regressions/<target>/ once fixed, and the normal test build replays it.
# Needs what scripts/install-test-deps.sh installs (clang and libclang-rt-14-dev for the fuzzers).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=$(nproc)
fuzz_seconds=${KEYBAKE_FUZZ_SECONDS:-60}
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(werror asan fuzz)

stamp() { echo "== ci-hardening: $* ($(date +%H:%M:%S), ${SECONDS}s)"; }

run_werror() {
  stamp "werror: configure + build"
  cmake -S . -B build-werror -DCMAKE_BUILD_TYPE=Release -DKEYBAKE_WERROR=ON -DKEYBAKE_TESTS=ON \
    >/dev/null
  cmake --build build-werror -j"$jobs"
}

run_asan() {
  stamp "asan: configure + build"
  # Everything but CUDA is built and tested, the renderer included (OSMesa's llvmpipe and
  # OpenImageIO are not instrumented; their process-lifetime allocations are suppressed in
  # tests/sanitizers/lsan.supp). CUDA is left out: its runtime does not run under ASan and
  # no GPU is here; the release build compiles and links it. The Python module is left out
  # too: an ASan extension loads only into a Python started with the ASan runtime preloaded;
  # the release build tests it, and its engine is the code the whole suite runs here.
  # clang: GCC 12's UBSan instrumentation triples the compile time of the template-heavy
  # tests (36 s against 12 s for tests/io/gltf_writer_test.cpp); the -Werror build and the
  # release build are GCC, so both compilers see the code.
  local flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" -DKEYBAKE_TESTS=ON \
    -DKEYBAKE_RENDER=ON -DKEYBAKE_CUDA=OFF -DKEYBAKE_PYTHON=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  stamp "asan: ctest"
  # keybake itself (run by the CLI tests) and its renderer plugin inherit these.
  # intercept_tls_get_addr=0: clang 14's runtime takes a thread's dynamic TLS block whose
  # address is 16 past a page for glibc 2.19's layout and reads a header there that glibc
  # 2.36 does not write; LeakSanitizer's scan then follows that garbage and its tracer dies
  # of SIGSEGV at exit (a render test failed 8 runs in 20 so; 20 of 20 passed with this).
  # Without the interception the dynamic TLS of the libraries the renderer loads is not a
  # root of the scan: that can only add leak reports, never hide one.
  export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:intercept_tls_get_addr=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  export KEYBAKE_GLTF_VALIDATOR="$root/scripts/validate-gltf.sh"
  ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 600
}

run_fuzz() {
  stamp "fuzz: configure + build"
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DKEYBAKE_FUZZ=ON -DKEYBAKE_TESTS=OFF -DKEYBAKE_RENDER=OFF -DKEYBAKE_CUDA=OFF >/dev/null
  cmake --build build-fuzz -j"$jobs" --target keybake_fuzzers
  local out=build-fuzz
  rm -rf "$out/seeds"
  "$out/tests/fuzz/keybake-make-seeds" "$out/seeds"
  rm -rf "$out/findings" "$out/logs"  # this run's findings only
  mkdir -p "$out/findings" "$out/logs"
  stamp "fuzz: $fuzz_seconds s per target, $jobs at a time"
  local targets=(ply off times frames names lines) pids=() names=() failed=0
  for t in "${targets[@]}"; do
    # The working corpus (first directory) grows and is kept between runs; the seeds and
    # the saved findings are read-only inputs.
    mkdir -p "$out/corpus/$t"
    local dict=()
    [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
    local regressions=()
    [ -d "tests/fuzz/regressions/$t" ] && regressions=("tests/fuzz/regressions/$t")
    # -malloc_limit_mb: one allocation over 64 MiB for an input of at most 64 KiB is a
    # reader trusting a count in the file.
    "$out/tests/fuzz/${t}_fuzz" -max_total_time="$fuzz_seconds" -timeout=10 -max_len=65536 \
      -rss_limit_mb=2048 -malloc_limit_mb=64 -print_final_stats=1 "${dict[@]}" \
      -artifact_prefix="$out/findings/$t-" "$out/corpus/$t" "$out/seeds/$t" "${regressions[@]}" \
      >"$out/logs/$t.log" 2>&1 &
    pids+=($!)
    names+=("$t")
    if [ ${#pids[@]} -ge "$jobs" ]; then
      wait "${pids[0]}" || { echo "fuzz: ${names[0]}: FINDING (see $out/logs/${names[0]}.log)"; failed=1; }
      pids=("${pids[@]:1}")
      names=("${names[@]:1}")
    fi
  done
  for i in "${!pids[@]}"; do
    wait "${pids[$i]}" || { echo "fuzz: ${names[$i]}: FINDING (see $out/logs/${names[$i]}.log)"; failed=1; }
  done
  for t in "${targets[@]}"; do
    echo "fuzz: $t: $(grep -E '^stat::number_of_executed_units' "$out/logs/$t.log" | awk '{print $2}') runs," \
      "corpus $(ls "$out/corpus/$t" | wc -l) inputs"
  done
  if [ "$failed" -ne 0 ] || [ -n "$(ls -A "$out/findings")" ]; then
    echo "fuzz: findings in $root/$out/findings:"
    ls -l "$out/findings"
    for t in "${targets[@]}"; do
      grep -E -m1 -A12 'ERROR: |runtime error|check_[a-z]+: ' "$out/logs/$t.log" || true
    done
    return 1
  fi
}

for step in "${steps[@]}"; do
  case "$step" in
    werror) run_werror ;;
    asan) run_asan ;;
    fuzz) run_fuzz ;;
    *) echo "ci-hardening: unknown step '$step' (werror, asan, fuzz)" >&2; exit 2 ;;
  esac
done
stamp "done: ${steps[*]}"
