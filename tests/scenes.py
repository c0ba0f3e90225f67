"""Hand-built demonstrations for learner tests (kinematic, see sparta_bt.synthetic)."""

import numpy as np

from sparta_bt.synthetic import Script


def toast(seed: int, noise: float = 0.002, hide: bool = False, distractor: bool = False):
    """Toast into the toaster, then onto the plate; the layout varies with the seed."""
    rng = np.random.default_rng(seed)
    s = Script(noise_pos=noise, noise_rot=np.deg2rad(1) if noise else 0.0, seed=seed)
    toaster = np.array([0.7, 0.2, 0.8]) + [*rng.uniform(-0.08, 0.08, 2), 0]
    plate = np.array([0.4, 0.35, 0.78]) + [*rng.uniform(-0.08, 0.08, 2), 0]
    cup = np.array([0.2, 0.1, 0.8]) + [*rng.uniform(-0.08, 0.08, 2), 0]
    s.add("toast", [0.5 + rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.8])
    s.add("toaster", toaster, [0, 0, rng.uniform(-0.3, 0.3)])
    s.add("plate", plate)
    s.add("cup", cup)
    s.add_hand("right_hand", [0.3, -0.3, 1.0])
    s.wait(0.5)
    if distractor:  # an unnecessary manipulation: the cup is lifted and put back
        s.move("right_hand", cup + [0, 0, 0.05], 1.0).wait(0.3).grasp("right_hand", "cup")
        s.move("right_hand", cup + [0, -0.1, 0.2], 0.8).move("right_hand", cup + [0, 0, 0.05], 0.8)
        s.release("right_hand").wait(0.3)
    s.move("right_hand", s.current["toast"][:3, 3] + [0, 0, 0.05], 1.2 + rng.uniform(0, 0.4)).wait(0.4)
    s.grasp("right_hand", "toast")
    s.move("right_hand", toaster + [0, 0, 0.25], 1.2).move("right_hand", toaster + [0, 0, 0.1], 0.6)
    s.release("right_hand").wait(0.4)
    s.move("right_hand", [0.5, -0.2, 1.1], 1.0).wait(0.5 + rng.uniform(0, 0.5))
    s.move("right_hand", toaster + [0, 0, 0.1], 1.0).wait(0.3).grasp("right_hand", "toast")
    s.move("right_hand", toaster + [0, 0, 0.25], 0.6).move("right_hand", plate + [0, 0, 0.05], 1.2)
    s.release("right_hand").wait(0.5)
    s.move("right_hand", [0.3, -0.3, 1.0], 1.0).wait(0.5)
    if hide:
        s.hide("toast", 4.5, 5.0).hide("right_hand", 8.0, 8.3)
    return s.demonstration()


TOAST_REFERENCE = [
    {"objects": ["toast"], "to": "right_hand", "reference": ["right_hand"]},
    {"objects": ["toast"], "to": "world", "reference": ["toaster"]},
    {"objects": ["toast"], "to": "right_hand", "reference": ["right_hand"]},
    {"objects": ["toast"], "to": "world", "reference": ["plate"]},
]


def two_hand_carry(seed: int = 0, noise: float = 0.002):
    """The left hand grasps a box, the right hand joins (merge), lets go (split), left places it."""
    s = Script(noise_pos=noise, noise_rot=np.deg2rad(1) if noise else 0.0, seed=seed)
    s.add("box", [0.6, 0.0, 0.8]).add("table_marker", [0.9, 0.4, 0.75])
    s.add_hand("left_hand", [0.4, 0.4, 1.0]).add_hand("right_hand", [0.4, -0.4, 1.0])
    s.wait(0.5).move("left_hand", [0.6, 0.15, 0.8], 1.0).wait(0.3).grasp("left_hand", "box")
    s.move("right_hand", [0.6, -0.15, 0.8], 1.0).wait(0.3).grasp("right_hand", "box")
    for target in ([0.6, 0.15, 1.0], [0.8, 0.15, 1.0], [0.8, 0.15, 0.8]):
        # both hands move together, rigidly, with the box
        start_l, start_r = s.current["left_hand"].copy(), s.current["right_hand"].copy()
        offset = start_r[:3, 3] - start_l[:3, 3]
        n = int(0.8 * s.rate)
        for i in range(1, n + 1):
            a = i / n
            a = 10 * a**3 - 15 * a**4 + 6 * a**5
            T = start_l.copy()
            T[:3, 3] = start_l[:3, 3] + a * (np.array(target) - start_l[:3, 3])
            s._set("left_hand", T)
            T2 = T.copy()
            T2[:3, 3] = T[:3, 3] + offset
            s.current["right_hand"] = T2
            s._record()
    s.wait(0.3).release("right_hand").move("right_hand", [0.4, -0.4, 1.0], 1.0)
    s.move("left_hand", [0.8, 0.15, 0.75], 0.6).wait(0.3).release("left_hand").wait(0.3)
    s.move("left_hand", [0.4, 0.4, 1.0], 1.0).wait(0.5)
    return s.demonstration()
