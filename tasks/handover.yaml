# One hand gives an object to the other: the right hand picks the baton up on its side and
# holds it out over the middle of the table, the left hand takes it by its other end (a
# merge), the right lets go (a split) and the left puts it on the mat on its side.
name: handover
description: Hand the baton from the right hand to the left, and put it on the left mat.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - {name: baton, class: baton, shape: box, size: [0.26, 0.04, 0.04], mass: 0.2, colour: [0.2, 0.4, 0.8],
     pose: {xyz: [0.62, -0.32, table]}, random: {x: 0.02, y: 0.02, yaw: 0.15},
     grasp: {hands: {right_hand: [-0.08, 0.0, -0.015], left_hand: [0.08, 0.0, -0.015]}}}  # one end each
  - {name: left_mat, class: mat, shape: box, size: [0.3, 0.14, 0.004], mass: 0.1, colour: [0.3, 0.55, 0.35],
     pose: {xyz: [0.72, 0.32, table]}, random: {x: 0.02, y: 0.02}}
demos: {dir: handover/demos, count: 8, seed: 7000, rate: 20}
script:
  - {grasp: baton, hand: right_hand}
  - {carry: baton, at: {relative_to: table, xyz: [-0.3, 0.0, 0.2]}, jitter: [0.02, 0.02, 0.1]}
  - {grasp: baton, hand: left_hand}
  - {wait: 0.6}
  - {release: baton, hand: right_hand}
  - {place: baton, on: left_mat, jitter: [0.01, 0.01, 0.1]}
learner: {name: sparta}
success:
  - on(baton, left_mat)
reference:
  - {objects: [baton], to: right_hand, reference: [right_hand]}
  - {type: merge, objects: [baton], to: left_hand, reference: [left_hand]}
  - {type: split, objects: [baton], to: right_hand, reference: []}
  - {objects: [baton], to: world, reference: [left_mat]}
time_limit: 120
