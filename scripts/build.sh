#!/usr/bin/env bash
# Configures and builds keybake (Release) into build/, or $KEYBAKE_BUILD_DIR (relative to the
# checkout). Extra arguments go to the cmake configure. Installs nothing: see
# scripts/install-deps.sh (and scripts/install-test-deps.sh for -DKEYBAKE_TESTS=ON, the
# default).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
build="${KEYBAKE_BUILD_DIR:-build}"

command -v cmake >/dev/null 2>&1 ||
  die "cmake was not found" "run scripts/install-deps.sh (it installs cmake and the compiler)"

# The configure's output is kept out of the way unless it fails.
log=$(new_log configure)
rc=0
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >"$log" 2>&1 || rc=$?
if [ "$rc" -ne 0 ]; then
  # From cmake's first error to the end (at most 80 lines), else the log's last lines.
  first=$(grep -n -m1 -E "^CMake Error" "$log" | cut -d: -f1 || true)
  echo "keybake: ---- cmake's output ----" >&2
  if [ -n "$first" ]; then
    tail -n +"$first" "$log" | head -n 80 | sed 's/^/  /' >&2
  else
    tail -n 40 "$log" | sed 's/^/  /' >&2
  fi
  echo "keybake: ----" >&2
  die "cmake could not configure $build (exit $rc; full log: $log)" \
      "a missing package: run scripts/install-deps.sh (scripts/install-test-deps.sh when the tests are on); a $build/ configured elsewhere: delete $build/CMakeCache.txt"
fi
rm -f "$log"

# The build's output streams as it goes; on a failure its first errors are repeated at the end.
log=$(new_log build)
rc=0
cmake --build "$build" -j"$(nproc)" 2>&1 | tee "$log" || rc=$?
if [ "$rc" -ne 0 ]; then
  echo "keybake: ---- first errors ----" >&2
  grep -m 20 -E "error:|Error [0-9]+|undefined reference|No space left" "$log" | sed 's/^/  /' >&2 || true
  echo "keybake: ----" >&2
  die "the build in $build failed (exit $rc; full log: $log)" \
      "fix the first error above and re-run; a missing header or library: run scripts/install-deps.sh"
fi
rm -f "$log"
