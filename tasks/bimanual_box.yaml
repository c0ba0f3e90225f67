# Two hands carry a box: the left hand takes it, the right joins (merge), both carry it,
# the right lets go (split) and the left sets it down. The box is open at the top; each hand
# takes one of its long walls by the rim, as the robot's fingers can.
name: bimanual_box
description: Carry the box with both hands onto the shelf board.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - name: box
    class: box
    shape: compound
    parts:
      - {shape: box, size: [0.20, 0.26, 0.01], offset: [0, 0, 0.005]}
      - {shape: box, size: [0.20, 0.01, 0.12], offset: [0, 0.125, 0.06]}
      - {shape: box, size: [0.20, 0.01, 0.12], offset: [0, -0.125, 0.06]}
      - {shape: box, size: [0.01, 0.24, 0.12], offset: [0.095, 0, 0.06]}
      - {shape: box, size: [0.01, 0.24, 0.12], offset: [-0.095, 0, 0.06]}
    mass: 0.8
    colour: [0.8, 0.6, 0.3]
    pose: {xyz: [0.65, -0.14, table]}
    random: {x: 0.02, y: 0.03, yaw: 0.15}
    grasp: {hands: {left_hand: [0.0, 0.125, -0.02], right_hand: [0.0, -0.125, -0.02]}}  # the rims of the long walls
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
