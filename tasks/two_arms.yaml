# Two arms, two blocks: the right hand puts the red block on its mat, the left hand the green
# block on its mat; the demonstrations do the two in either order, so the learned skeleton
# has an unordered group and the robot moves both arms at once.
name: two_arms
description: The red block onto the right mat with the right hand, the green block onto the left mat with the left, in either order.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - {name: red_block, class: red block, shape: box, size: [0.06, 0.06, 0.06], mass: 0.15, colour: [0.85, 0.15, 0.15],
     pose: {xyz: [0.62, -0.32, table]}, random: {x: 0.03, y: 0.03, yaw: 0.3}}
  - {name: green_block, class: green block, shape: box, size: [0.06, 0.06, 0.06], mass: 0.15, colour: [0.15, 0.7, 0.2],
     pose: {xyz: [0.62, 0.40, table]}, random: {x: 0.03, y: 0.03, yaw: 0.3}}
  - {name: right_mat, class: mat, shape: box, size: [0.14, 0.14, 0.004], mass: 0.1, colour: [0.3, 0.35, 0.6],
     pose: {xyz: [0.80, -0.16, table]}, random: {x: 0.02, y: 0.02}}
  - {name: left_mat, class: mat, shape: box, size: [0.14, 0.14, 0.004], mass: 0.1, colour: [0.3, 0.55, 0.35],
     pose: {xyz: [0.80, 0.26, table]}, random: {x: 0.02, y: 0.02}}
demos: {dir: two_arms/demos, count: 8, seed: 6000, rate: 20}
script:
  - unordered:
      - [{pick_place: red_block, hand: right_hand, on: right_mat, jitter: [0.005, 0.005, 0.1]}]
      - [{pick_place: green_block, hand: left_hand, on: left_mat, jitter: [0.005, 0.005, 0.1]}]
learner: {name: sparta}
success:
  - on(red_block, right_mat)
  - on(green_block, left_mat)
reference:
  - unordered:
      - [{objects: [red_block], to: right_hand, reference: [right_hand]}, {objects: [red_block], to: world, reference: [right_mat]}]
      - [{objects: [green_block], to: left_hand, reference: [left_hand]}, {objects: [green_block], to: world, reference: [left_mat]}]
time_limit: 120
