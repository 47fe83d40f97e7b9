#!/usr/bin/env bash
# Prints the path of the nvcc binary that the nvcc on the PATH runs, and exits 1 when there is
# none. An nvcc on the PATH may be a wrapper script that execs the real one elsewhere (this
# project's CI machines have /usr/local/bin/nvcc so). CMake before 3.20 or so looks for the
# CUDA headers and cudart beside the compiler it is given, so the GPU check scripts give it
# the real one (nvcc's own _HERE_ in its --dryrun listing), in CUDACXX.
set -uo pipefail
command -v nvcc >/dev/null || exit 1
here=$(timeout 30 nvcc --dryrun -c -x cu /dev/null 2>&1 | sed -n 's/^#\$ _HERE_=//p' | head -1)
[ -n "$here" ] && [ -x "$here/nvcc" ] || exit 1
echo "$here/nvcc"
