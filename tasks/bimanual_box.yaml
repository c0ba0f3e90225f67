# Two hands carry a box: the left hand takes it, the right joins (merge), both carry it,
# the right lets go (split) and the left sets it down.
name: bimanual_box
description: Carry the box with both hands onto the shelf board.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - {name: box, class: box, shape: box, size: [0.2, 0.24, 0.14], mass: 0.8, colour: [0.8, 0.6, 0.3],
     pose: {xyz: [0.65, -0.14, table]}, random: {x: 0.02, y: 0.03, yaw: 0.15},
     grasp: {half_width: 0.135}}
  - {name: board, class: board, shape: box, size: [0.28, 0.28, 0.03], mass: 1.5, colour: [0.5, 0.4, 0.35],
     pose: {xyz: [0.7, 0.26, table]}, random: {x: 0.02, y: 0.02}}
demos: {dir: bimanual_box/demos, count: 8, seed: 5000, rate: 20}
script:
  - {grasp: box, hand: [left_hand, right_hand]}
  - {place: box, on: board, jitter: [0.01, 0.01, 0.1]}
learner: {name: sparta}
success:
  - on(box, board)
reference:
  - {objects: [box], to: left_hand, reference: [left_hand]}
  - {type: merge, objects: [box], to: right_hand, reference: [right_hand]}
  - {type: split, objects: [box], to: right_hand, reference: [board]}
  - {objects: [box], to: world, reference: [board]}
time_limit: 90
