"""Regenerate tests/fixtures/pr2_fk.npz from the official PR2 description in ../shared.

    cd tests && python make_fixtures.py

Stores 100 random configurations of the torso and both arms and, for each, the reference
pose (from yourdfpy on the official URDF) of both tool frames and of every arm link, so the
kinematics test has something to hold our model against when ../shared is absent.
"""
import numpy as np
import yourdfpy

from conftest import ROOT, SHARED
from test_robot import ARM_LINKS, JOINTS, random_configs

ref = yourdfpy.URDF.load(str(SHARED / "reference" / "pr2" / "pr2.urdf"), load_meshes=False,
                         build_collision_scene_graph=False, load_collision_meshes=False)
Q = random_configs(100)
poses = np.zeros((len(Q), len(ARM_LINKS), 4, 4))
for n, q in enumerate(Q):
    ref.update_cfg(dict(zip(JOINTS, q)))
    for k, link in enumerate(ARM_LINKS):
        poses[n, k] = ref.get_transform(link, "base_footprint")
np.savez_compressed(ROOT / "tests" / "fixtures" / "pr2_fk.npz", joints=np.array(JOINTS), links=np.array(ARM_LINKS), q=Q, poses=poses)
print("wrote tests/fixtures/pr2_fk.npz")
