# Carry a tray with a cup standing on it to the other end of the table: both move together.
name: tray_carry
description: Carry the tray, with the cup standing on it, onto the target mat.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - name: tray
    class: tray
    shape: compound
    parts:
      - {shape: box, size: [0.30, 0.22, 0.01], offset: [0, 0, 0.005]}
      - {shape: box, size: [0.30, 0.01, 0.03], offset: [0, 0.105, 0.015]}
      - {shape: box, size: [0.30, 0.01, 0.03], offset: [0, -0.105, 0.015]}
      - {shape: box, size: [0.01, 0.22, 0.03], offset: [0.145, 0, 0.015]}
      - {shape: box, size: [0.01, 0.22, 0.03], offset: [-0.145, 0, 0.015]}
    mass: 0.5
    colour: [0.35, 0.25, 0.15]
    pose: {xyz: [0.72, -0.3, table]}
    random: {x: 0.02, y: 0.02}
    grasp: {offset: [-0.12, 0.0, -0.02]}      # the hand takes the tray by its near rim
  - {name: cup, class: cup, shape: cylinder, size: [0.035, 0.08], mass: 0.15, colour: [0.9, 0.85, 0.2],
     pose: {xyz: [0.74, -0.3, 0.73]}, random: {x: 0.02, y: 0.02}}
  - {name: target_mat, class: place mat, shape: box, size: [0.3, 0.24, 0.004], mass: 0.1, colour: [0.3, 0.55, 0.35],
     pose: {xyz: [0.72, 0.12, table]}, random: {x: 0.02, y: 0.02}}
demos: {dir: tray_carry/demos, count: 8, seed: 4000, rate: 20}
script:
  - {grasp: tray, hand: right_hand}
  - {place: tray, on: target_mat, jitter: [0.01, 0.01, 0.0]}
learner: {name: sparta}
success:
  - on(tray, target_mat)
  - on(cup, tray)
  - upright(cup)
reference:
  - {objects: [cup, tray], to: right_hand, reference: [right_hand]}
  - {objects: [cup, tray], to: world, reference: [target_mat]}
time_limit: 90
