# Stack three blocks: green on red, then blue on green. One arm.
name: stack
description: Stack the green block on the red one, then the blue block on the green one.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - {name: red_block, class: block, shape: box, size: [0.06, 0.06, 0.06], mass: 0.15, colour: [0.85, 0.15, 0.15],
     pose: {xyz: [0.75, -0.1, table]}, random: {x: 0.04, y: 0.04, yaw: 0.4}}
  - {name: green_block, class: block, shape: box, size: [0.06, 0.06, 0.06], mass: 0.15, colour: [0.15, 0.7, 0.2],
     pose: {xyz: [0.62, -0.34, table]}, random: {x: 0.04, y: 0.04, yaw: 0.4}}
  - {name: blue_block, class: block, shape: box, size: [0.06, 0.06, 0.06], mass: 0.15, colour: [0.15, 0.3, 0.85],
     pose: {xyz: [0.63, 0.12, table]}, random: {x: 0.04, y: 0.04, yaw: 0.4}}
demos: {dir: stack/demos, count: 8, seed: 2000, rate: 20}
script:
  - {pick_place: green_block, hand: right_hand, on: red_block, jitter: [0.005, 0.005, 0.1]}
  - {pick_place: blue_block, hand: right_hand, on: green_block, jitter: [0.005, 0.005, 0.1]}
learner: {name: sparta}
success:
  - on(green_block, red_block)
  - on(blue_block, green_block)
reference:
  - {objects: [green_block], to: right_hand, reference: [right_hand]}
  - {objects: [green_block], to: world, reference: [red_block]}
  - {objects: [blue_block], to: right_hand, reference: [right_hand]}
  - {objects: [blue_block], to: world, reference: [green_block]}
time_limit: 120
