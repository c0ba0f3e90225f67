"""Pictures of the simulation: the PR2 drawn with its meshes, the camera, tags, videos and the window."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT
from PIL import Image
from xwd import read_xwd

from sparta_bt.sim import video as video_mod
from sparta_bt.sim.camera import Camera, place_tags
from sparta_bt.sim.world import World
from sparta_bt.task import load_task

DOCS = os.environ.get("SPARTA_BT_DOCS_PICTURES") == "1"  # also write docs/*.png


def cli(*args, env=None, **kw):
    return subprocess.run(
        [sys.executable, "-m", "sparta_bt.cli", *args], capture_output=True, text=True, env=env, timeout=600, **kw
    )


def test_sim_show_draws_the_pr2_with_its_own_meshes(tmp_path):
    out = tmp_path / "scene.png"
    r = cli("sim", "show", str(ROOT / "tasks" / "toast.yaml"), "-o", str(out), "--width", "400", "--height", "300")
    assert r.returncode == 0 and f"wrote {out}" in r.stdout, r.stderr
    assert r.stderr == ""  # no PyBullet or GL banner
    image = np.asarray(Image.open(out))
    assert image.shape == (300, 400, 3) and image.std() > 20
    with World(load_task(ROOT / "tasks" / "toast.yaml")) as world:
        p = world.p
        shapes = p.getVisualShapeData(world.robot, **world.kw)
        files = {s[4].decode() for s in shapes if s[2] == p.GEOM_MESH}
        meshes = ROOT / "robots" / "pr2" / "meshes"
        assert len(files) >= 15 and all(Path(f).parent == meshes for f in files)  # the shipped meshes, all found
        for i in range(-1, p.getNumJoints(world.robot, **world.kw)):  # the physics sees primitives only
            # (PyBullet turns the wheels' cylinders into hulls of its own, with no file)
            assert all(not c[4].endswith(b".stl") for c in p.getCollisionShapeData(world.robot, i, **world.kw))
    if DOCS:
        cli("sim", "show", str(ROOT / "tasks" / "toast.yaml"), "-o", str(ROOT / "docs" / "scene.png"))


def test_the_camera_sees_each_object_where_it_says_it_does():
    task = load_task(ROOT / "tasks" / "stack.yaml")
    with World(task) as world:
        world.settle(0.2)
        cam = world.camera(640, 480)
        image = world.render(cam, labels=False, shadow=False)
        for o in task.objects:
            top = world.object_pose(o.name) @ np.array([0, 0, o.height / 2 - 0.005, 1.0])
            x, y = np.round(cam.project(top[:3])[0]).astype(int)
            assert 0 <= x < 640 and 0 <= y < 480
            patch = image[y - 1 : y + 2, x - 1 : x + 2].reshape(-1, 3).mean(axis=0) / 255
            others = [np.linalg.norm(np.asarray(q.colour[:3]) - patch) for q in task.objects]
            assert int(np.argmin(others)) == task.objects.index(o), (o.name, patch)
        # a point the camera is told lies in front of it projects back where it was asked for
        at = cam.ray_point(100, 50, 2.0)
        assert np.allclose(cam.project(at)[0], [100, 50], atol=1e-6)
    labelled = World(task)
    try:
        assert not np.array_equal(labelled.render(cam, shadow=False), labelled.render(cam, labels=False, shadow=False))
    finally:
        labelled.close()


def test_tags_never_cover_each_other_even_when_their_objects_do():
    rng = np.random.default_rng(3)
    anchors = np.r_[np.full((6, 2), 200.0), rng.uniform(0, 400, (20, 2)), [[-5, 10], [np.nan, 3]]]
    sizes = [(float(rng.uniform(30, 90)), 14.0) for _ in anchors]
    boxes = place_tags(anchors, sizes, 400, 300)
    assert boxes[-1] is None and boxes[-2] is None  # outside the picture, or not seen
    placed = [b for b in boxes if b is not None]
    assert len(placed) >= 20
    for i, a in enumerate(placed):
        assert 0 <= a[0] and a[2] <= 400 and 0 <= a[1] and a[3] <= 300
        for b in placed[i + 1 :]:
            assert not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3])


def test_a_video_is_an_mp4_or_where_no_encoder_is_installed_a_gif(tmp_path, monkeypatch):
    import imageio.v2 as imageio

    if not video_mod.mp4_available():
        pytest.skip("imageio-ffmpeg is not installed (pip install 'sparta-bt[video]')")

    frames = [np.full((48, 64, 3), k * 20, np.uint8) for k in range(8)]
    mp4 = video_mod.Video(tmp_path / "a.mp4", fps=10)
    for f in frames:
        mp4.add(f)
    assert mp4.close() == tmp_path / "a.mp4" and mp4.note == ""
    with imageio.get_reader(tmp_path / "a.mp4") as r:
        assert r.count_frames() == 8 and r.get_meta_data()["fps"] == 10
    monkeypatch.setattr(video_mod, "mp4_available", lambda: False)
    gif = video_mod.Video(tmp_path / "b.mp4", fps=10)
    for f in frames:
        gif.add(f)
    assert gif.close() == tmp_path / "b.gif" and "GIF" in gif.note
    assert Image.open(tmp_path / "b.gif").n_frames == 8
    assert video_mod.Video(tmp_path / "c.mp4").close() is None and not (tmp_path / "c.mp4").exists()
    monkeypatch.undo()
    odd = video_mod.Video(tmp_path / "odd.mp4", fps=10)  # H.264 wants even sides: an odd one is padded
    for _ in range(3):
        odd.add(np.zeros((241, 321, 3), np.uint8))
    odd.close()
    with imageio.get_reader(tmp_path / "odd.mp4") as r:
        assert r.count_frames() == 3 and r.get_data(0).shape == (242, 322, 3)


def test_camera_fits_what_it_must_show():
    cam = Camera(target=(0.0, 0.0, 0.0), azimuth=30, elevation=20, width=320, height=240)
    pts = np.array([[1.0, 1.0, 0.0], [-1.0, -1.0, 0.5], [0.0, 1.5, 1.0]])
    fitted = cam.fitted(pts, margin=0.1)
    px = fitted.project(pts)
    assert px[:, 0].min() >= 0.1 * 320 - 1 and px[:, 0].max() <= 0.9 * 320 + 1
    assert px[:, 1].min() >= 0.1 * 240 - 1 and px[:, 1].max() <= 0.9 * 240 + 1
    closer = fitted.with_(distance=fitted.distance * 0.9).project(pts)  # the nearest that fits
    assert (
        closer[:, 0].min() < 0.1 * 320
        or closer[:, 0].max() > 0.9 * 320
        or closer[:, 1].min() < 0.1 * 240
        or (closer[:, 1].max() > 0.9 * 240)
    )


@pytest.fixture
def display(tmp_path):
    """A virtual X server of its own (the number it chose, ``-displayfd``) whose screen is kept as a file."""
    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb)")
    fb = tmp_path / "fb"
    fb.mkdir()
    r, w = os.pipe()
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", str(w), "-screen", "0", "1024x768x24", "-fbdir", str(fb), "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        pass_fds=(w,),
    )
    os.close(w)
    with os.fdopen(r) as f:
        number = f.readline().strip()
    assert number.isdigit(), "Xvfb did not start"
    yield f":{number}", fb / "Xvfb_screen0"
    proc.terminate()
    proc.wait(5)


def _lines_until(stream, text: str, seconds: float) -> list[str]:
    """Lines read from ``stream`` until one holds ``text`` (the last), or ``seconds`` pass (AssertionError)."""
    import selectors

    sel = selectors.DefaultSelector()
    sel.register(stream, selectors.EVENT_READ)
    lines: list[str] = []
    deadline = time.time() + seconds
    while time.time() < deadline:
        if sel.select(timeout=max(0.0, deadline - time.time())):
            line = stream.readline()
            if not line:
                break
            lines.append(line)
            if text in line:
                return lines
    raise AssertionError(f"no {text!r} within {seconds} s: " + "".join(lines))


def _held_stack_run(display_name: str, out: Path, *extra: str) -> subprocess.Popen:
    """``sparta-bt run tasks/stack.yaml --sim --gui-hold`` on ``display_name``, its output piped."""
    return subprocess.Popen(
        [sys.executable, "-m", "sparta_bt.cli", "run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--gui-hold"]
        + [*extra, "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "DISPLAY": display_name},
        # Ctrl-C as from a terminal: a test session started in the background inherits SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def test_the_window_shows_the_run_and_stays_open_after_it(display, tmp_path):
    name, screen = display
    proc = _held_stack_run(name, tmp_path / "run", "--seed", "2")
    try:
        assert proc.stderr is not None
        _lines_until(proc.stderr, "the window stays open", 400)  # the run is done when the window is held
        time.sleep(1.0)  # a frame or two after the last
        shot = read_xwd(screen)[:768, :1024]
        assert shot.std() > 20  # a scene, not an empty window
        red = (shot[..., 0] > 150) & (shot[..., 1] < 60) & (shot[..., 2] < 60)
        assert red.sum() > 20  # the red block, where the run put it
        assert proc.poll() is None  # still open
        if DOCS:
            Image.fromarray(shot).save(ROOT / "docs" / "gui.png")
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0 and "task achieved" in stdout, stdout + stderr
    assert "the window showed the run at real time" in stdout
    assert "ven = " not in stdout + stderr and "pybullet build time" not in stdout + stderr  # no GL/PyBullet banner


def test_a_demonstration_plays_back_as_a_video_with_both_kinds_of_event(tmp_path):
    import imageio.v2 as imageio

    from sparta_bt.demo import load

    demo_file = ROOT / "tasks" / "toast" / "demos" / "demo_00.csv"
    out = tmp_path / "play.mp4"
    r = cli("demos", "play", str(demo_file), "-o", str(out), "--fps", "4", "--speed", "4", "--width", "320")
    assert r.returncode == 0, r.stderr
    demo = load(demo_file)
    expected = int(np.floor((demo.t[-1] - demo.t[0]) / 1.0)) + 1  # a frame per second of the recording
    assert f"wrote {out}: {expected} frames" in r.stdout
    with imageio.get_reader(out) as reader:
        assert reader.count_frames() == expected and reader.get_data(0).shape == (480, 320, 3)
    if DOCS:
        with imageio.get_reader(out) as reader:
            Image.fromarray(reader.get_data(expected // 3)).save(ROOT / "docs" / "play.png")


def test_playback_poses_the_recording_and_marks_misses_and_extras():
    from sparta_bt.demo import load
    from sparta_bt.events import Event
    from sparta_bt.sim.playback import Playback, task_beside

    demo_file = ROOT / "tasks" / "toast" / "demos" / "demo_00.csv"
    demo = load(demo_file)
    assert task_beside(demo_file) == ROOT / "tasks" / "toast.yaml"
    first = demo.events[0]
    extra = Event("add", frozenset({"cup"}), "right_hand", t=float(first.t) + 0.1)
    playback = Playback(demo, None, generated=[extra])  # no task: boxes on a table laid under them
    try:
        k = demo.n_frames // 2
        playback.pose_at(float(demo.t[k]))
        for i, name in enumerate(demo.names):
            if demo.visible[k, i] and name in playback.world.bodies:
                assert np.allclose(playback.world.object_pose(name)[:3, 3], demo.poses[k, i, :3, 3], atol=1e-6)
        before = playback.lines(float(first.t) - 0.01)
        assert before[1].endswith("-") and before[2].endswith("-")  # nothing has happened yet
        lines = playback.lines(float(first.t) + 0.2)
        assert str(first) in lines[1] and "(missed)" in lines[1]  # the label has no generated partner
        assert str(extra) in lines[2] and "(extra)" in lines[2]  # and the generated event no labelled one
        image = playback.frame(float(demo.t[k]), playback.camera(320, 240))
        assert image.shape == (240, 320, 3)
    finally:
        playback.close()


def test_a_demonstration_plays_in_the_window(display):
    name, screen = display
    demo_file = ROOT / "tasks" / "toast" / "demos" / "demo_00.csv"
    r = cli("demos", "play", str(demo_file), "--speed", "10", "--learner", "none", env={**os.environ, "DISPLAY": name})
    assert r.returncode == 0 and "played" in r.stdout, r.stdout + r.stderr
    assert "ven = " not in r.stdout + r.stderr


def test_without_a_display_the_window_fails_with_one_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    r = cli("run", str(ROOT / "tasks" / "stack.yaml"), "--sim", "--gui", "-o", str(tmp_path / "r"), env=env)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("error: cannot open PyBullet's window")
    assert "xvfb-run" in r.stderr


def test_an_interrupted_run_closes_its_window_and_a_finished_one_says_so(display, tmp_path, monkeypatch):
    name, _ = display
    proc = _held_stack_run(name, tmp_path / "run")
    try:
        assert proc.stdout is not None
        _lines_until(proc.stdout, "t=   2.", 400)  # running
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=30)  # an interrupted run does not hold its window
    finally:
        if proc.poll() is None:
            proc.kill()
    assert "the window stays open" not in stderr
    from sparta_bt.robot import load_robot
    from sparta_bt.sim.backend import make_sim

    task = load_task(ROOT / "tasks" / "stack.yaml")
    monkeypatch.setenv("DISPLAY", name)
    sim = make_sim(task, load_robot(task.robot_config), gui=True, hold=True)
    sim.finish("t = 1.0 s   finished: task achieved")
    assert sim.world.viewer.shown["status"].endswith("finished: task achieved")  # sent to the window at once
    sim.hold = False
    sim.close()
