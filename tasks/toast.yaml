# Toast into the toaster, then onto a plate; then the plate (with the toast) onto a tray
# beside a coffee cup. One arm.
name: toast
description: Toast into the toaster, then onto the plate; the plate onto the tray beside the cup.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - name: toast
    class: toast
    shape: box
    size: [0.10, 0.03, 0.14]
    mass: 0.06
    colour: [0.86, 0.64, 0.36]
    pose: {xyz: [0.6, -0.36, table]}
    random: {x: 0.02, y: 0.03}
    grasp: {offset: [0.0, 0.0, -0.008]}     # a little lower than the top: a firmer hold
  - name: toaster
    class: toaster
    shape: compound          # a body with a slot of 0.14 x 0.06 x 0.08 m
    parts:
      - {shape: box, size: [0.20, 0.13, 0.06], offset: [0, 0, 0.03]}
      - {shape: box, size: [0.20, 0.035, 0.08], offset: [0, -0.0475, 0.10]}
      - {shape: box, size: [0.20, 0.035, 0.08], offset: [0, 0.0475, 0.10]}
      - {shape: box, size: [0.03, 0.06, 0.08], offset: [-0.085, 0, 0.10]}
      - {shape: box, size: [0.03, 0.06, 0.08], offset: [0.085, 0, 0.10]}
    mass: 2.0
    colour: [0.75, 0.1, 0.1]
    pose: {xyz: [0.82, -0.24, table]}
    random: {x: 0.02, y: 0.02}
  - name: plate
    class: plate
    shape: cylinder
    size: [0.09, 0.015]
    mass: 0.3
    colour: [0.95, 0.95, 0.95]
    pose: {xyz: [0.66, -0.02, table]}
    random: {x: 0.02, y: 0.02}
    grasp: {offset: [-0.085, 0.0, 0.008]}     # by the rim nearest the robot
  - name: tray
    class: tray
    shape: compound          # a tray with a rim
    parts:
      - {shape: box, size: [0.32, 0.24, 0.01], offset: [0, 0, 0.005]}
      - {shape: box, size: [0.32, 0.01, 0.03], offset: [0, 0.115, 0.015]}
      - {shape: box, size: [0.32, 0.01, 0.03], offset: [0, -0.115, 0.015]}
      - {shape: box, size: [0.01, 0.24, 0.03], offset: [0.155, 0, 0.015]}
      - {shape: box, size: [0.01, 0.24, 0.03], offset: [-0.155, 0, 0.015]}
    mass: 0.6
    colour: [0.35, 0.25, 0.15]
    pose: {xyz: [0.88, 0.2, table]}
    random: {x: 0.015, y: 0.015}
  - name: cup
    class: coffee cup
    shape: cylinder
    size: [0.04, 0.09]
    mass: 0.2
    colour: [0.2, 0.35, 0.8]
    pose: {xyz: [0.95, 0.25, 0.73]}
    random: {x: 0.01, y: 0.01}
demos: {dir: toast/demos, count: 8, seed: 1000, rate: 20, noise_pos: 0.002, noise_rot_deg: 1.0}
script:
  - {grasp: toast, hand: right_hand}
  - {place: toast, at: {relative_to: toaster, xyz: [0, 0, 0.06]}, jitter: [0.003, 0.003, 0.0]}
  - {grasp: toast, hand: right_hand}
  - {place: toast, on: plate, jitter: [0.01, 0.01, 0.2]}
  - {grasp: plate, hand: right_hand}
  - {place: plate, at: {relative_to: cup, xyz: [-0.14, -0.06, 0.0]}, jitter: [0.01, 0.01, 0.2]}
learner: {name: sparta}
success:
  - on(toast, plate)
  - on(plate, tray)
  - near(plate, cup, 0.25)
  - upright(cup)
reference:
  - {objects: [toast], to: right_hand, reference: [right_hand]}
  - {objects: [toast], to: world, reference: [toaster]}
  - {objects: [toast], to: right_hand, reference: [right_hand]}
  - {objects: [toast], to: world, reference: [plate]}
  - {objects: [plate, toast], to: right_hand, reference: [right_hand]}
  - {objects: [plate, toast], to: world, reference: [cup]}
time_limit: 150
