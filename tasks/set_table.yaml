# Set the table: the plate onto the place mat, then fork and knife beside it, in either order.
name: set_table
description: The plate onto the mat; then the fork left and the knife right of it, in either order.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - {name: mat, class: place mat, shape: box, size: [0.26, 0.36, 0.004], mass: 0.1, colour: [0.3, 0.55, 0.35],
     pose: {xyz: [0.76, -0.08, table]}, random: {x: 0.02, y: 0.02}}
  - {name: plate, class: plate, shape: cylinder, size: [0.09, 0.015], mass: 0.3, colour: [0.95, 0.95, 0.95],
     pose: {xyz: [0.6, -0.42, table]}, random: {x: 0.02, y: 0.02}}
  - {name: fork, class: fork, shape: box, size: [0.02, 0.18, 0.012], mass: 0.05, colour: [0.7, 0.7, 0.75],
     pose: {xyz: [0.62, 0.24, table]}, random: {x: 0.02, y: 0.02, yaw: 0.3}}
  - {name: knife, class: knife, shape: box, size: [0.018, 0.2, 0.01], mass: 0.05, colour: [0.55, 0.55, 0.6],
     pose: {xyz: [0.88, -0.42, table]}, random: {x: 0.02, y: 0.02, yaw: 0.3}}
demos: {dir: set_table/demos, count: 8, seed: 3000, rate: 20}
script:
  - {pick_place: plate, hand: right_hand, on: mat, jitter: [0.01, 0.01, 0.0]}
  - unordered:
      - [{pick_place: fork, hand: right_hand, at: {relative_to: mat, xyz: [0.0, 0.13, 0.004]}, jitter: [0.01, 0.005, 0.05]}]
      - [{pick_place: knife, hand: right_hand, at: {relative_to: mat, xyz: [0.0, -0.13, 0.004]}, jitter: [0.01, 0.005, 0.05]}]
learner: {name: sparta}
success:
  - on(plate, mat)
  - near(fork, plate, 0.2)
  - near(knife, plate, 0.2)
reference:
  - {objects: [plate], to: right_hand, reference: [right_hand]}
  - {objects: [plate], to: world, reference: [mat]}
  - unordered:
      - [{objects: [fork], to: right_hand, reference: [right_hand]}, {objects: [fork], to: world, reference: [mat]}]
      - [{objects: [knife], to: right_hand, reference: [right_hand]}, {objects: [knife], to: world, reference: [mat]}]
time_limit: 150
