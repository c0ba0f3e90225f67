"""Regenerate tests/fixtures/pr2_fk.npz from the official PR2 description in ../shared.

    cd tests && python make_fixtures.py

Stores 100 random configurations of the torso and both arms and, for each, the reference
pose (from yourdfpy on the official URDF) of both tool frames and of every arm link, so the
kinematics test has something to hold our model against when ../shared is absent.
"""

import numpy as np
from conftest import ROOT
from test_robot import ARM_LINKS, JOINTS, poses_from_reference, random_configs

Q = random_configs(100)
np.savez_compressed(
    ROOT / "tests" / "fixtures" / "pr2_fk.npz",
    joints=np.array(JOINTS),
    links=np.array(ARM_LINKS),
    q=Q,
    poses=poses_from_reference(Q),
)
print("wrote tests/fixtures/pr2_fk.npz")
