"""Fixtures of the Python module's tests: a realistic pose set written as binary PLY (a bending,
breathing tube of quads with UVs, like a limb exported from Blender), and the keybake binary.

ctest runs these with PYTHONPATH=build/python and KEYBAKE_BIN=build/keybake
(tests/CMakeLists.txt)."""

import math
import os
import struct
import subprocess

import numpy as np
import pytest

KEYBAKE = os.environ.get("KEYBAKE_BIN", "keybake")


def tube(rings=60, around=48, poses=7, seed=1):
    """(poses, m, 3) float64 positions, quad faces, per-vertex UVs and RGBA colours."""
    v = np.linspace(0.0, 1.0, rings)
    a = np.linspace(0.0, 2 * math.pi, around, endpoint=False)
    vv, aa = np.meshgrid(v, a, indexing="ij")
    rng = np.random.default_rng(seed)
    out = []
    for k in range(poses):
        bend = 0.9 * math.sin(0.8 * k)  # the limb bends and breathes from pose to pose
        r = 0.12 * (1.0 + 0.15 * math.sin(1.3 * k) * np.sin(math.pi * vv))
        x = r * np.cos(aa)
        z = r * np.sin(aa)
        y = vv * 1.6
        xb = x * np.cos(bend * vv) + y * np.sin(bend * vv)
        yb = -x * np.sin(bend * vv) + y * np.cos(bend * vv)
        p = np.stack([xb, yb, z], axis=-1).reshape(-1, 3)
        p += rng.normal(0, 1e-4, p.shape)  # scan noise: no two poses alike
        out.append(p)
    positions = np.array(out)
    faces = []
    for i in range(rings - 1):
        for j in range(around):
            j1 = (j + 1) % around
            faces.append((i * around + j, i * around + j1, (i + 1) * around + j1, (i + 1) * around + j))
    uvs = np.stack([aa / (2 * math.pi), vv], axis=-1).reshape(-1, 2)
    colors = np.stack([vv, 0.5 + 0.0 * vv, 1.0 - vv, 1.0 + 0.0 * vv], axis=-1).reshape(-1, 4)
    return positions, faces, uvs, colors


def write_ply(path, positions, faces, uvs=None):
    """A binary little-endian PLY as Blender writes it (float x y z [s t], uchar-count faces)."""
    m = len(positions)
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {m}",
              "property float x", "property float y", "property float z"]
    if uvs is not None:
        header += ["property float s", "property float t"]
    header += [f"element face {len(faces)}", "property list uchar uint vertex_indices", "end_header"]
    cols = [positions] if uvs is None else [positions, uvs]
    vertices = np.hstack(cols).astype("<f4")
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode())
        f.write(vertices.tobytes())
        for face in faces:
            f.write(struct.pack("<B", len(face)) + struct.pack(f"<{len(face)}I", *face))


@pytest.fixture(scope="session")
def pose_dir(tmp_path_factory):
    """A directory of 7 binary PLY poses of 2880 vertices with UVs."""
    d = tmp_path_factory.mktemp("poses")
    positions, faces, uvs, _ = tube()
    for k, p in enumerate(positions):
        write_ply(d / f"limb_{k + 1:02d}.ply", p, faces, uvs)
    return d


@pytest.fixture(scope="session")
def tube_arrays():
    return tube()


def run_cli(*args, cwd=None):
    """Runs the keybake binary; returns the CompletedProcess (text)."""
    return subprocess.run([KEYBAKE, *map(str, args)], capture_output=True, text=True, cwd=cwd)


@pytest.fixture
def cli():
    return run_cli
