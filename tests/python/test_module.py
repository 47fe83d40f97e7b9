"""import keybake: arrays in and out against the CLI's files and a float64 reference, the same
bytes from keybake.write and keybake bake, errors, interruption, flat memory, zero-copy views."""

import concurrent.futures
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import keybake
from conftest import KEYBAKE, run_cli, tube, write_ply


def bezier2_reference(positions, key_times, t):
    """The paper's chained quadratic Bézier in float64 (docs/schemes.md#bezier2), written
    independently of keybake's weights."""
    p = len(positions)
    t = min(max(t, key_times[0]), key_times[-1])
    segments = (p - 1) // 2
    for j in range(segments):
        a, b = key_times[2 * j], key_times[2 * j + 2]
        if t <= b or (j == segments - 1 and p % 2 == 1):
            u = (t - a) / (b - a)
            return ((1 - u) ** 2 * positions[2 * j] + 2 * u * (1 - u) * positions[2 * j + 1]
                    + u * u * positions[2 * j + 2])
    a, b = key_times[p - 2], key_times[p - 1]  # even p: the last interval is linear
    u = (t - a) / (b - a)
    return (1 - u) * positions[p - 2] + u * positions[p - 1]


def test_module_builds_and_describes_itself():
    assert keybake.__version__
    assert "bezier2" in keybake.schemes
    assert "positions" in keybake.Poses.from_arrays.__doc__
    assert "KeyboardInterrupt" in keybake.write.__doc__
    stub = os.path.join(os.path.dirname(keybake.__file__), "__init__.pyi")
    assert os.path.exists(stub) and "def bake(" in open(stub).read()
    assert issubclass(keybake.InputError, ValueError)


def test_read_poses_matches_the_files(pose_dir, tube_arrays):
    positions, faces, uvs, _ = tube_arrays
    poses = keybake.read_poses(pose_dir)
    assert (poses.count, poses.vertex_count, poses.face_count) == (7, 2880, 2832)
    assert len(poses) == 7
    assert [os.path.basename(n) for n in poses.names] == [f"limb_{k:02d}.ply" for k in range(1, 8)]
    np.testing.assert_array_equal(poses.positions, positions.astype(np.float32))
    assert poses.faces[5] == faces[5]
    np.testing.assert_array_equal(poses.uvs, uvs.astype(np.float32))
    assert poses.colors is None
    # Paths as a list, pathlib objects and @lists work as on the command line.
    same = keybake.read_poses([pose_dir / f"limb_{k:02d}.ply" for k in range(1, 8)])
    np.testing.assert_array_equal(same.positions, poses.positions)


def test_views_are_zero_copy_and_read_only(pose_dir):
    poses = keybake.read_poses(pose_dir)
    a, b = poses.positions, poses.positions
    assert a.dtype == np.float32 and a.shape == (7, 2880, 3) and a.flags.c_contiguous
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]  # no copy
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1.0
    # The view keeps the poses alive.
    view = keybake.read_poses(pose_dir).positions
    np.testing.assert_array_equal(view, a)
    offsets, indices = poses.face_offsets, poses.face_indices
    assert offsets.dtype == np.uint32 and len(offsets) == poses.face_count + 1
    assert tuple(indices[offsets[5]:offsets[6]]) == poses.faces[5]


def test_bake_equals_the_float64_reference(pose_dir):
    poses = keybake.read_poses(pose_dir)
    frames = keybake.bake(poses, fps=24)
    times = keybake.timeline(poses, fps=24)
    keys = keybake.key_times(poses)
    assert frames.shape == (len(times), 2880, 3) and frames.dtype == np.float32
    assert len(times) == 29  # 1.2 s at 24 fps: floor(28.8) + 1
    ref_positions = poses.positions.astype(np.float64)
    worst = max(np.abs(frames[f] - bezier2_reference(ref_positions, keys, t)).max()
                for f, t in enumerate(times))
    assert worst < 1e-6  # float32 of positions within 2 units: a few ulps
    # The weights keybake reports make the same frame.
    w = keybake.weights("bezier2", keys, times[7])
    assert abs(sum(x for _, x in w) - 1.0) < 1e-12
    np.testing.assert_allclose(sum(x * ref_positions[k] for k, x in w), frames[7], atol=1e-6)
    # A time outside the keyframes', or not a number, is refused as --time refuses it.
    assert keybake.weights("bezier2", keys, keys[-1]) == [(len(keys) - 1, 1.0)]
    for t in (float("nan"), keys[-1] + 1, -1.0, float("inf")):
        with pytest.raises(keybake.InputError, match="outside the keyframe times"):
            keybake.weights("bezier2", keys, t)


@pytest.mark.parametrize("scheme", ["bezier2", "linear", "catmull-rom", "bspline",
                                    "bezier2-through", "bezier"])
def test_bake_equals_the_cli_frame_files(pose_dir, tmp_path, scheme):
    out = tmp_path / "frames"
    r = run_cli("bake", pose_dir, "-o", out / "f_%04d.ply", "--scheme", scheme,
                "--times", "0,0.1,0.3,0.35,0.6,0.7,1.0", "-q")
    assert r.returncode == 0, r.stderr
    poses = keybake.read_poses(pose_dir)
    frames = keybake.bake(poses, scheme=scheme, times=[0, 0.1, 0.3, 0.35, 0.6, 0.7, 1.0])
    files = keybake.read_poses(out)  # the CLI's frames, read back (float32, exact)
    assert files.count == len(frames) == 31
    np.testing.assert_array_equal(files.positions, frames)


def test_frames_iterates_what_bake_returns(pose_dir):
    poses = keybake.read_poses(pose_dir)
    whole = keybake.bake(poses, scheme="catmull-rom", frames="5:12")
    it = keybake.frames(poses, scheme="catmull-rom", frames=range(5, 12))
    assert len(it) == 7
    seen = list(it)
    assert [f for f, _, _ in seen] == list(range(5, 12))
    np.testing.assert_allclose([t for _, t, _ in seen], keybake.timeline(poses, frames=(5, 12)))
    for i, (_, _, p) in enumerate(seen):
        np.testing.assert_array_equal(p, whole[i])
    # numpy integers are frame numbers too; a bool or a float is not.
    np.testing.assert_array_equal(keybake.bake(poses, scheme="catmull-rom",
                                               frames=(np.int64(5), np.int32(12))), whole)
    np.testing.assert_array_equal(keybake.bake(poses, frames=np.int64(3)),
                                  keybake.bake(poses, frames=3))
    for bad in (True, np.True_, 2.0):
        with pytest.raises(keybake.InputError, match="frames: expected"):
            keybake.bake(poses, frames=bad)


def test_from_arrays_gives_the_frames_of_the_files(pose_dir, tube_arrays):
    positions, faces, uvs, _ = tube_arrays
    from_files = keybake.bake(keybake.read_poses(pose_dir))
    # float64, a list of quads
    a = keybake.Poses.from_arrays(positions, faces, uvs=uvs)
    np.testing.assert_array_equal(keybake.bake(a), from_files)
    # not C-contiguous (a transposed copy viewed back), integer-free int array of faces
    fortran = np.asfortranarray(positions)
    b = keybake.Poses.from_arrays(fortran, np.array(faces, dtype=np.int64))
    assert not fortran.flags.c_contiguous
    np.testing.assert_array_equal(keybake.bake(b), from_files)
    # triangles as an (f, 3) array
    tris = np.array([(f[0], f[1], f[2]) for f in faces] + [(f[0], f[2], f[3]) for f in faces])
    c = keybake.Poses.from_arrays(positions.astype(np.float32), tris)
    assert c.face_count == 2 * len(faces) and c.faces[0] == tuple(tris[0])


def test_bad_arrays_raise_input_error(tube_arrays):
    positions, faces, uvs, colors = tube_arrays
    cases = [
        (lambda: keybake.Poses.from_arrays(positions[:, :, :2], faces), "expected shape"),
        (lambda: keybake.Poses.from_arrays(positions[0], faces), "unexpected shape"),
        (lambda: keybake.Poses.from_arrays(np.where(np.arange(3) == 1, np.nan, positions), faces),
         "not a finite number"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, 1, 99999)]), "out of range"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, -1, 2)]), "out of range"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, 1)]), "at least 3"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, 1.7, 2)]),
         r"faces\[0\]: 1.7 is not a vertex index"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, "1", 2)]), "is not a vertex index"),
        (lambda: keybake.Poses.from_arrays(positions, [(0, 1, 2**64)]), "past 2\\^63 out of range"),
        (lambda: keybake.Poses.from_arrays(positions, np.array([[0, 1, 2**63 + 5]], np.uint64)),
         "past 2\\^63 out of range"),
        (lambda: keybake.Poses.from_arrays(positions, faces, colors=np.ones((3, 2880, 4))),
         "colors: expected shape"),
        (lambda: keybake.Poses.from_arrays(positions, faces, uvs=uvs[:10]), "uvs: expected shape"),
        (lambda: keybake.Poses.from_arrays(positions, faces, names=["a", "b"]), "2 names for 7"),
        (lambda: keybake.Poses.from_arrays(positions.astype(str), faces), "expected numbers"),
        (lambda: keybake.bake(keybake.Poses.from_arrays(positions[:1], faces)), "at least 2"),
        (lambda: keybake.Poses.from_arrays(positions, faces, colors=np.full((2880, 3), 128.0)),
         r"colors: 128\.0+ at pose 0, vertex 0, channel 0: expected 0\.\.1"),
        (lambda: keybake.Poses.from_arrays(positions, faces, colors=-np.ones((2880, 4))),
         "expected 0..1"),
    ]
    for call, text in cases:
        with pytest.raises(keybake.InputError, match=text):
            call()


def test_integer_colours_are_normalized(tube_arrays):
    """uint8 colours (PLY's uchar, trimesh's vertex_colors) are 0..255, uint16 0..65535."""
    positions, faces, _, _ = tube_arrays
    rgba = np.random.RandomState(1).randint(0, 256, (2880, 4)).astype(np.uint8)
    a = keybake.Poses.from_arrays(positions, faces, colors=rgba)
    np.testing.assert_allclose(a.colors[0], rgba / np.float32(255), rtol=1e-6)
    b = keybake.Poses.from_arrays(positions, faces, colors=rgba.astype(np.uint16) * 257)
    np.testing.assert_allclose(b.colors[0], a.colors[0], rtol=1e-6)
    c = keybake.Poses.from_arrays(positions, faces, colors=(rgba[:, :3] > 127).astype(np.int64))
    np.testing.assert_array_equal(c.colors[0, :, :3], (rgba[:, :3] > 127).astype(np.float32))


def test_errors_carry_the_cli_messages(pose_dir, tmp_path):
    poses = keybake.read_poses(pose_dir)
    with pytest.raises(keybake.InputError, match=r'--scheme bezir: unknown scheme \(did you mean "bezier'):
        keybake.bake(poses, scheme="bezir")
    with pytest.raises(keybake.InputError, match="--threads 0"):
        keybake.bake(poses, threads=0)
    with pytest.raises(keybake.InputError, match="--fps"):
        keybake.bake(poses, fps=-1)
    with pytest.raises(keybake.InputError, match="--times"):
        keybake.bake(poses, times=[0, 1, 2])
    with pytest.raises(keybake.InputError, match="--frames"):
        keybake.bake(poses, frames="40:50")
    for call in (lambda: keybake.read_poses([]), lambda: keybake.write([], tmp_path / "a.glb")):
        with pytest.raises(keybake.InputError, match="no poses"):
            call()
    # A bytes path is a path, as os.fsdecode reads it; ext is --ext.
    assert keybake.read_poses(os.fsencode(str(pose_dir))).count == poses.count
    assert keybake.write(pose_dir, tmp_path / "a.glb", dry_run=True, ext="ply")["frames"] > 0
    with pytest.raises(keybake.InputError, match="--ext off"):
        keybake.write(pose_dir, tmp_path / "a.glb", dry_run=True, ext="off")
    with pytest.raises(keybake.UnavailableError, match="--device cuda"):
        keybake.bake(poses, device="cuda")
    with pytest.raises(keybake.InputError, match="no such file|does not exist|not found"):
        keybake.read_poses(tmp_path / "missing.ply")
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n")
    with pytest.raises(keybake.InputError, match="bad.ply"):
        keybake.read_poses(bad)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError):
        keybake.write(poses, blocker / "anim.glb")
    with pytest.raises(keybake.InputError, match="anim.xyz"):
        keybake.write(poses, tmp_path / "anim.xyz")


@pytest.mark.parametrize("name,options,flags", [
    ("anim.glb", {}, []),
    ("anim.glb", {"scheme": "catmull-rom", "gltf_curve": "exact", "fps": 24},
     ["--scheme", "catmull-rom", "--gltf-curve", "exact", "--fps", "24"]),
    ("anim.glb", {"compress": True, "up": "z"}, ["--compress", "--up", "z"]),
    ("anim.gltf", {"times": [0, 0.1, 0.2, 0.5, 0.6, 0.9, 1.0]}, ["--times", "0,0.1,0.2,0.5,0.6,0.9,1.0"]),
    ("anim.pc2", {"frames": (3, 17)}, ["--frames", "3:17"]),
    ("f/frame_%04d.ply", {"frames": "0:9", "ascii": True}, ["--frames", "0:9", "--ascii"]),
    ("f/frame_%04d.obj", {"scheme": "linear"}, ["--scheme", "linear"]),
    ("still.ply", {"time": 0.33}, ["--time", "0.33"]),
])
def test_write_gives_the_cli_bytes_and_summary(pose_dir, tmp_path, name, options, flags):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    py_dir.mkdir()
    cli_dir.mkdir()
    poses = keybake.read_poses(pose_dir)
    summary = keybake.write(poses, py_dir / name, **options)
    r = run_cli("bake", pose_dir, "-o", cli_dir / name, "--json", "-q", *flags)
    assert r.returncode == 0, r.stderr
    expected = json.loads(r.stdout)
    py_files = sorted(p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file())
    cli_files = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file())
    assert py_files == cli_files and py_files
    for rel in py_files:
        assert (py_dir / rel).read_bytes() == (cli_dir / rel).read_bytes(), rel
    # The same summary, but for the timings and memory (and the output folder in paths and
    # messages); Poses hold every keyframe, so no keyframe window streamed them.
    for s in (summary, expected):
        s.pop("seconds")
        s.pop("peak_memory_mib")
        s["keyframe_window"] = s["keyframe_window"]["support"]
    assert json.loads(json.dumps(summary).replace(str(py_dir), str(cli_dir))) == expected
    # Paths instead of Poses: the same again.
    again = tmp_path / "again"
    keybake.write(pose_dir, again / name, **options)
    for rel in py_files:
        assert (again / rel).read_bytes() == (py_dir / rel).read_bytes(), rel


def test_write_from_arrays_and_dry_run(tube_arrays, tmp_path):
    positions, faces, uvs, colors = tube_arrays
    poses = keybake.Poses.from_arrays(positions, faces, colors=colors, uvs=uvs)
    assert poses.colors.shape == (1, 2880, 4)
    plan = keybake.write(poses, tmp_path / "anim.glb", dry_run=True)
    assert plan["dry_run"] and plan["frames"] == 37 and not (tmp_path / "anim.glb").exists()
    assert [k["path"] for k in plan["keyframes"]] == [f"pose_{k}" for k in range(7)]
    s = keybake.write(poses, tmp_path / "anim.glb")
    assert s["texture_coordinates"] and s["frames"] == 37 and s["inputs"][0] == "pose_0"
    data = (tmp_path / "anim.glb").read_bytes()
    assert data[:4] == b"glTF" and len(data) == int.from_bytes(data[8:12], "little")
    # no_texture drops the UVs from the file, not from the caller's poses
    keybake.write(poses, tmp_path / "plain.glb", no_texture=True)
    assert poses.uvs is not None
    assert b"TEXCOORD_0" in data and b"TEXCOORD_0" not in (tmp_path / "plain.glb").read_bytes()


def test_views_outlive_writes_and_threads_share_poses(tube_arrays, tmp_path):
    """A view of Poses.uvs taken before a write stays valid after it (the write works on a
    copy), and writes of one Poses on several threads, with and without no_texture, each
    get the Poses as they are: every .glb keeps its UVs, and so do the Poses."""
    positions, faces, uvs, _ = tube_arrays
    poses = keybake.Poses.from_arrays(positions, faces, uvs=uvs)
    view = poses.uvs
    keybake.write(poses, tmp_path / "a.glb")
    keybake.write(poses, tmp_path / "b.glb", dry_run=True)
    keybake.write(poses, tmp_path / "c.pc2", no_texture=True)
    junk = [bytearray(b"\xff" * view.nbytes) for _ in range(64)]  # reuse what was freed
    np.testing.assert_array_equal(view, uvs.astype(np.float32))
    assert poses.uvs.__array_interface__["data"][0] == view.__array_interface__["data"][0]
    del junk

    def plain(i):
        keybake.write(poses, tmp_path / f"plain{i}.pc2", no_texture=True, threads=1)

    def textured(i):
        keybake.write(poses, tmp_path / f"tex{i}.glb", threads=1)
        return b"TEXCOORD_0" in (tmp_path / f"tex{i}.glb").read_bytes()

    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        jobs = [pool.submit(plain if i % 2 else textured, i) for i in range(24)]
        results = [j.result() for j in jobs]
    assert all(results[0::2]), "a textured write lost its UVs to a no_texture one"
    np.testing.assert_array_equal(poses.uvs, uvs.astype(np.float32))


def test_one_frames_iterator_shared_by_threads():
    """Threads that share one frames() iterator take turns: every frame once, each equal to
    bake()'s (it deadlocked, or blended frames into one another)."""
    positions, faces, _, _ = tube(rings=300, around=200, poses=5)  # 60k vertices
    poses = keybake.Poses.from_arrays(positions, faces)
    for threads in (None, 1):
        ref = keybake.bake(poses, scheme="catmull-rom", fps=60, threads=threads)
        it = keybake.frames(poses, scheme="catmull-rom", fps=60, threads=threads)
        got, lock = {}, threading.Lock()

        def drain():
            for f, _, pos in it:
                with lock:
                    assert f not in got
                    got[f] = pos

        workers = [threading.Thread(target=drain, daemon=True) for _ in range(3)]
        for w in workers:
            w.start()
        for w in workers:
            w.join(timeout=30)
            assert not w.is_alive(), "the iterator deadlocked"
        assert sorted(got) == list(range(len(ref)))
        for f, pos in got.items():
            np.testing.assert_array_equal(pos, ref[f])


def test_warnings_are_python_warnings(tmp_path, tube_arrays):
    positions, faces, uvs, _ = tube_arrays
    poses = keybake.Poses.from_arrays(positions, faces, uvs=uvs, texture=str(tmp_path / "gone.png"))
    with pytest.warns(UserWarning, match="gone.png"):
        s = keybake.write(poses, tmp_path / "anim.glb")
    assert any("gone.png" in w for w in s["warnings"])


def test_parallel_batch_conversion(tmp_path):
    """Many pose sets at once on threads (the GIL is released while baking)."""
    sets = []
    for i in range(4):
        positions, faces, _, _ = tube(rings=30, around=24, poses=5, seed=i)
        sets.append(keybake.Poses.from_arrays(positions, faces))
    serial = [keybake.bake(p, threads=1) for p in sets]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda p: keybake.bake(p, threads=1), sets))
        outputs = list(pool.map(lambda ip: keybake.write(ip[1], tmp_path / f"set{ip[0]}.glb"),
                                enumerate(sets)))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)
    assert [o["outputs"] for o in outputs] == [[str(tmp_path / f"set{i}.glb")] for i in range(4)]


def rss_mib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def test_frames_keeps_memory_flat():
    positions, faces, _, _ = tube(rings=200, around=100, poses=5)  # 20k vertices, 240 KB a frame
    poses = keybake.Poses.from_arrays(positions, faces)
    it = keybake.frames(poses, fps=2500)  # 0.8 s at 2500 fps: 2001 frames (480 MB if kept)
    n = 0
    for f, t, p in it:
        n += 1
        if n == 100:
            start = rss_mib()
    assert n == 2001
    assert rss_mib() - start < 16


INTERRUPT = textwrap.dedent("""
    import os, signal, sys, threading, time
    import keybake
    from conftest import tube
    positions, faces, _, _ = tube(rings=300, around=200, poses=5)  # 60k vertices
    poses = keybake.Poses.from_arrays(positions, faces)
    out, delay = sys.argv[1], float(sys.argv[3])
    threading.Timer(delay, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    start = time.monotonic()
    try:
        if sys.argv[2] == "write":
            keybake.write(poses, out + "/f_%05d.ply", fps=3000)   # 2401 frames, 1.7 GB
        else:
            keybake.bake(poses, fps=800)                            # 641 frames, 460 MB
        print("finished")
    except KeyboardInterrupt:
        print("interrupted %.3f" % (time.monotonic() - start - delay))
""")


@pytest.mark.parametrize("call", ["write", "bake"])
def test_ctrl_c_raises_keyboard_interrupt_and_leaves_no_partial_file(tmp_path, call):
    script = tmp_path / "interrupt.py"
    script.write_text(INTERRUPT)
    out = tmp_path / "out"
    out.mkdir()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [os.path.dirname(__file__), os.environ.get("PYTHONPATH", "")]))
    # The signal half a second into writing 2401 files, but 20 ms into the in-memory bake,
    # which can take under 0.1 s on a fast machine.
    delay = "0.5" if call == "write" else "0.02"
    r = subprocess.run([sys.executable, str(script), str(out), call, delay],
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    assert words[0] == "interrupted", r.stdout
    assert float(words[1]) < 1.0  # prompt: within a second of the signal
    names = sorted(os.listdir(out))
    if call == "write":
        assert names and len(names) < 2401  # some frames done, not all
        assert all(n.startswith("f_") and n.endswith(".ply") for n in names), names
        last = keybake.read_poses(out / names[-1])  # every file left is complete
        assert last.vertex_count == 60000


def test_corner_uvs_split_at_seams_as_the_readers_do(tube_arrays):
    positions, faces, uvs, _ = tube_arrays
    # The tube's seam: the last column of quads wraps to u = 0, where it should read u = 1.
    corner = []
    for f in faces:
        us = [uvs[v] for v in f]
        wraps = max(u[0] for u in us) > 0.9
        corner += [(1.0 if wraps and u[0] == 0 else u[0], u[1]) for u in us]
    poses = keybake.Poses.from_arrays(positions, faces, corner_uvs=np.array(corner))
    assert poses.vertex_count == 2880 + 60  # one more vertex per ring on the seam
    np.testing.assert_array_equal(poses.positions[:, 2880:], poses.positions[:, 0:2880:48])
    assert poses.uvs.shape == (2940, 2) and (poses.uvs[2880:, 0] == 1.0).all()
    frames = keybake.bake(poses)
    np.testing.assert_array_equal(frames[:, 2880:], frames[:, 0:2880:48])  # seams stay closed
    with pytest.raises(keybake.InputError, match="corner_uvs: expected shape"):
        keybake.Poses.from_arrays(positions, faces, corner_uvs=np.zeros((5, 2)))


def test_segment_times_and_degree():
    keys = [0.0, 0.2, 0.4, 0.6, 0.8]
    assert keybake.segment_times("bezier2", keys) == [0.0, 0.4, 0.8]
    assert keybake.segment_times("linear", keys) == keys
    assert keybake.degree("catmull-rom", 5) == 3 and keybake.degree("bezier", 5) == 4
    assert keybake.degree("bezier", keyframes=3) == 2
    for bad in (-1, 1):
        with pytest.raises(keybake.InputError, match="at least 2 keyframes"):
            keybake.degree("bezier", bad)
    with pytest.raises(keybake.InputError, match="not greater than"):
        keybake.segment_times("linear", [0.0, 0.5, 0.2])
