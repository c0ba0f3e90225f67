# Stress set 'waypoint', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_waypoint
description: The right hand holds the cup tipped over the bowl for a while, then puts it on the coaster.
demos: {dir: waypoint/demos, count: 8, seed: 7600}
generator: {module: sparta_bt.stress, scenario: waypoint, switches: {}, decimals: 5}
# The cup is held still, tipped over the bowl, between its grasp and its release: a waypoint
# step (beyond the paper's Add steps) relative to the bowl.
reference:
  - {objects: [cup], to: right_hand, reference: [right_hand]}
  - {type: waypoint, objects: [cup], to: right_hand, reference: [bowl]}
  - {objects: [cup], to: world, reference: [coaster]}
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 30.0, distractors: [remote, bottle, keys]}
  demo_01.csv: {rate: 20.0, distractors: [book, bottle]}
  demo_02.csv: {rate: 30.0, distractors: [sponge]}
  demo_03.csv: {rate: 60.0, distractors: [sponge]}
  demo_04.csv: {rate: 30.0, distractors: [bottle]}
  demo_05.csv: {rate: 20.0, distractors: [jar, apple]}
  demo_06.csv: {rate: 60.0, distractors: [phone, apple]}
  demo_07.csv: {rate: 20.0, distractors: [book, jar, sponge]}
