# Pour: tip the beads in the cup into the bowl, then put the cup back on its coaster.
# The tilt leaves no Add event: the learner finds it as a waypoint (the cup held still, tipped over the bowl).
name: pour
description: Pour the cup's beads into the bowl, then put the cup back on the coaster.
table: {size: [0.8, 1.2, 0.72], center: [0.9, 0.0]}
robot: {config: ../robots/pr2/pr2.yaml, base: [0.2, 0.05, 0.0]}
objects:
  - name: cup
    class: cup
    shape: compound        # open at the top: a floor and eight walls
    parts:
      - {shape: cylinder, size: [0.035, 0.006], offset: [0, 0, 0.003]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [0.0325, 0.0000, 0.048, 0, 0, 0.0000]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [0.0230, 0.0230, 0.048, 0, 0, 0.7854]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [0.0000, 0.0325, 0.048, 0, 0, 1.5708]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [-0.0230, 0.0230, 0.048, 0, 0, 2.3562]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [-0.0325, 0.0000, 0.048, 0, 0, 3.1416]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [-0.0230, -0.0230, 0.048, 0, 0, 3.9270]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [-0.0000, -0.0325, 0.048, 0, 0, 4.7124]}
      - {shape: box, size: [0.005, 0.0290, 0.084], offset: [0.0230, -0.0230, 0.048, 0, 0, 5.4978]}
    mass: 0.15
    colour: [0.2, 0.35, 0.8]
    pose: {xyz: [0.64, -0.3, 0.725]}
    random: {x: 0.02, y: 0.02}
    contents: {count: 10, radius: 0.007, mass: 0.004}   # beads, for poured(cup, bowl, f)
    grasp: {offset: [0.0, 0.0, -0.02], yaw: 1.5708}     # the fingers on the sides the cup does not pour over
  - {name: coaster, class: coaster, shape: cylinder, size: [0.05, 0.005], mass: 0.05, colour: [0.3, 0.3, 0.3],
     pose: {xyz: [0.64, -0.3, table]}, random: {x: 0.02, y: 0.02}}
  - name: bowl
    class: bowl
    shape: compound
    parts:
      - {shape: cylinder, size: [0.06, 0.01], offset: [0, 0, 0.005]}
      - {shape: box, size: [0.16, 0.02, 0.06], offset: [0, 0.07, 0.03]}
      - {shape: box, size: [0.16, 0.02, 0.06], offset: [0, -0.07, 0.03]}
      - {shape: box, size: [0.02, 0.12, 0.06], offset: [0.07, 0, 0.03]}
      - {shape: box, size: [0.02, 0.12, 0.06], offset: [-0.07, 0, 0.03]}
    mass: 0.4
    colour: [0.9, 0.9, 0.85]
    pose: {xyz: [0.78, 0.0, table]}
    random: {x: 0.03, y: 0.03}
demos: {dir: pour/demos, count: 8, seed: 6000, rate: 20}
script:
  - {grasp: cup, hand: right_hand}
  - {tilt: cup, over: bowl, angle: 110, offset: [0.0, -0.03]}
  - {place: cup, on: coaster, jitter: [0.005, 0.005, 0.0]}
learner: {name: sparta}
success:
  - poured(cup, bowl, 0.8)
  - on(cup, coaster)
  - upright(cup)
reference:
  - {objects: [cup], to: right_hand, reference: [right_hand]}
  - {type: waypoint, objects: [cup], to: right_hand, reference: [bowl]}
  - {objects: [cup], to: world, reference: [coaster]}
time_limit: 90
