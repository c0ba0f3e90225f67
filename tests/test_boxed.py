import numpy as np
import pytest
from conftest import boxed_scenes, requires_boxed

from sparta_bt import demo as dm
from sparta_bt.demo import DemoFormatError
from sparta_bt.importers import boxed


@requires_boxed
def test_every_shared_scene_converts_and_loads(tmp_path):
    scenes = boxed_scenes()
    assert len(scenes) == 40
    written = boxed.import_scenes(scenes, tmp_path)
    demos = dm.load_dir(tmp_path)
    assert len(demos) == len(written) == 40
    for d in demos:
        grasps = [e for e in d.events if e.to != "world"]
        releases = [e for e in d.events if e.to == "world"]
        assert len(grasps) == len(releases) >= 6
        # one grasp and one release per packed object, grasp first, in carry order
        assert [next(iter(e.objects)) for e in d.events[0::2]] == [next(iter(e.objects)) for e in d.events[1::2]]
        assert len({next(iter(e.objects)) for e in grasps}) == len(grasps)
        assert all(a.t <= b.t for a, b in zip(d.events, d.events[1:]))
        assert d.manipulators == ("right_hand",)
        objects = ~d.manipulator
        assert d.visible[:, objects].all()
        # z is up: everything rests on a table top well above the floor, below 2 m
        z = d.poses[:, objects, 2, 3]
        assert 0.3 < np.median(z) < 1.5 and z.max() < 2.0
        # frames are proper rotations (right-handed)
        R = d.poses[0, objects, :3, :3]
        assert np.allclose(np.linalg.det(R), 1.0, atol=1e-6)
        # during each carry, the gripper moves rigidly with its object and stays close to it
        h = d.index("right_hand")
        for g, r in zip(grasps, releases):
            o = d.index(next(iter(g.objects)))
            inside = (d.t >= g.t) & (d.t <= r.t) & d.visible[:, h]
            assert inside.sum() >= 1
            dist = np.linalg.norm(d.poses[inside, h, :3, 3] - d.poses[inside, o, :3, 3], axis=1)
            assert dist.max() < 0.35 and np.ptp(dist) < 1e-6
        assert 15 < d.rate < 25


@requires_boxed
def test_z_up_gravity_direction():
    d = boxed.read_scene(boxed_scenes()[0])
    # objects are lifted during carries: the highest point of a carry is above its start
    g = d.events[0]
    o = d.index(next(iter(g.objects)))
    i0 = np.searchsorted(d.t, g.t)
    i1 = np.searchsorted(d.t, d.events[1].t)
    assert d.poses[i0:i1, o, 2, 3].max() > d.poses[i0, o, 2, 3] + 0.05


def test_scene_errors_are_located(tmp_path):
    with pytest.raises(DemoFormatError, match="PickPlace_dataset.json"):
        boxed.read_scene(tmp_path)
    (tmp_path / "PickPlace_dataset.json").write_text('[{"id": "001 x(Clone)-1", "pickRotation": 3}]')
    with pytest.raises(DemoFormatError, match="pickRotation"):
        boxed.read_scene(tmp_path)
    (tmp_path / "PickPlace_dataset.json").write_text('[\n{"id": ')
    with pytest.raises(DemoFormatError) as err:
        boxed.read_scene(tmp_path)
    assert err.value.line == 2


def test_class_names():
    assert boxed.class_of("004 sugar box(Clone)-8620") == "004 sugar box"
    assert boxed.class_of("004 sugar box-23852") == "004 sugar box"
    assert boxed.slug("004 sugar box") == "004_sugar_box"


@requires_boxed
def test_a_real_scene_plays_back_on_a_table_laid_under_it():
    from sparta_bt.sim.playback import Playback

    d = boxed.read_scene(boxed_scenes()[0])
    playback = Playback(d, None)  # no task: a box per object, a table under their lowest start
    try:
        top = playback.scene.table["height"]
        starts = [playback.scene.object(n).pose[2, 3] for n in d.names if n in playback.world.bodies]
        assert abs(top - min(starts)) < 1e-9 and len(starts) == (~d.manipulator).sum()
        g = d.events[0]  # mid-carry, the carried object is where the recording has it
        t = float((g.t + d.events[1].t) / 2)
        playback.pose_at(t)
        k = np.searchsorted(d.t, t, side="right") - 1
        o = next(iter(g.objects))
        assert np.allclose(playback.world.object_pose(o)[:3, 3], d.poses[k, d.index(o), :3, 3], atol=1e-6)
        image = playback.frame(t, playback.camera(320, 240))
        assert image.shape == (240, 320, 3) and image.std() > 10
    finally:
        playback.close()
