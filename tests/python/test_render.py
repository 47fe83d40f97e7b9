"""keybake.render: the renderer plugin driven from Python gives the CLI's bytes and summary."""

import json
import shutil

import numpy as np
import pytest

import keybake
from conftest import run_cli

pytestmark = pytest.mark.skipif(not keybake.has_render, reason="built without the renderer")

SMALL = {"width": 96, "height": 64, "samples": 1}
SMALL_FLAGS = ["--width", "96", "--height", "64", "--samples", "1"]


@pytest.mark.parametrize("name,options,flags", [
    ("f/frame_%04d.png", {"frames": "0:4"}, ["--frames", "0:4"]),
    ("f/turn_%03d.png", {"turntable": 6, "pose": 3, "elevation": 25.0, "camera_distance": 4.0},
     ["--turntable", "6", "--pose", "3", "--elevation", "25", "--camera-distance", "4"]),
    ("anim.gif", {"frames": (2, 8), "wireframe": True, "background": "#ffffff"},
     ["--frames", "2:8", "--wireframe", "--background", "#ffffff"]),
])
def test_render_gives_the_cli_bytes_and_summary(pose_dir, tmp_path, name, options, flags):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    py_dir.mkdir()
    cli_dir.mkdir()
    poses = keybake.read_poses(pose_dir)
    summary = keybake.render(poses, py_dir / name, **SMALL, **options)
    r = run_cli("render", pose_dir, "-o", cli_dir / name, "--json", "-q", *SMALL_FLAGS, *flags)
    assert r.returncode == 0, r.stderr
    expected = json.loads(r.stdout)
    py_files = sorted(p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file())
    cli_files = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file())
    assert py_files == cli_files and py_files
    for rel in py_files:
        assert (py_dir / rel).read_bytes() == (cli_dir / rel).read_bytes(), rel
    assert summary["frames"] == expected["frames"]
    # The same summary, but for the timings and memory; Poses hold every keyframe, so no
    # keyframe window streamed them (the CLI's did).
    for s in (summary, expected):
        for key in ("seconds", "peak_memory_mib"):
            s.pop(key, None)
        s["keyframe_window"] = s["keyframe_window"]["support"]
    assert json.loads(json.dumps(summary).replace(str(py_dir), str(cli_dir))) == expected


def test_render_from_arrays_and_contact_sheet(tube_arrays, tmp_path):
    positions, faces, uvs, colors = tube_arrays
    poses = keybake.Poses.from_arrays(positions, faces, colors=colors)
    s = keybake.render(poses, None, contact_sheet=tmp_path / "sheet.png", **SMALL)
    assert s["outputs"] == [str(tmp_path / "sheet.png")]
    data = (tmp_path / "sheet.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"


def test_render_options_are_checked(pose_dir, tmp_path):
    poses = keybake.read_poses(pose_dir)
    with pytest.raises(keybake.InputError, match='no option widht \\(did you mean "width"\\?\\)'):
        keybake.render(poses, tmp_path / "f_%04d.png", widht=64)
    with pytest.raises(keybake.InputError, match="width='wide': expected a whole number"):
        keybake.render(poses, tmp_path / "f_%04d.png", width="wide")
    with pytest.raises(keybake.InputError, match="width=True: expected a whole number"):
        keybake.render(poses, tmp_path / "f_%04d.png", width=True)
    s = keybake.render(poses, tmp_path / "np" / "still.png", pose=0, width=np.int64(40), height=30)
    assert (s["width"], s["height"]) == (40, 30)
    shutil.rmtree(tmp_path / "np")
    with pytest.raises(keybake.InputError, match="times='0,1': expected a sequence of seconds"):
        keybake.render(poses, tmp_path / "f_%04d.png", times="0,1")
    # --times-file and --ext by their Python names.
    times = tmp_path.parent / "render_times.txt"
    times.write_text("\n".join(str(0.1 * k) for k in range(poses.count)))
    plan = keybake.render(pose_dir, tmp_path / "f_%04d.png", dry_run=True, times_file=times,
                          ext="ply")
    assert [k["time"] for k in plan["keyframes"]] == pytest.approx([0.1 * k for k in range(poses.count)])
    with pytest.raises(keybake.InputError, match="--ext off"):
        keybake.render(pose_dir, tmp_path / "f_%04d.png", dry_run=True, ext="off")
    with pytest.raises(keybake.InputError, match="--turntable"):
        keybake.render(poses, tmp_path / "f_%04d.png", turntable=0)
    with pytest.raises(keybake.InputError, match="anim.xyz"):
        keybake.render(poses, tmp_path / "anim.xyz")
    plan = keybake.render(poses, tmp_path / "f_%04d.png", dry_run=True, **SMALL)
    assert plan["dry_run"] and not list(tmp_path.iterdir())


def test_render_video(pose_dir, tmp_path):
    poses = keybake.read_poses(pose_dir)
    s = keybake.render(poses, tmp_path / "turn.mp4", turntable=12, label="{frame}", **SMALL)
    assert s["frames"] == 12 and s["video"]["codec"] == "h264"
    assert s["video"]["pix_fmt"] == "yuv420p"
    data = (tmp_path / "turn.mp4").read_bytes()
    assert data[4:8] == b"ftyp" and data.find(b"moov") < data.find(b"mdat")  # +faststart
    r = run_cli("render", pose_dir, "-o", tmp_path / "cli.mp4", "--turntable", "12",
                "--label", "{frame}", "-q", *SMALL_FLAGS)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli.mp4").read_bytes() == data
