# Stress set 'two_hands', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_two_hands
description: Left hand puts the cup on the coaster while the right puts the bowl on the mat, at the same time.
demos: {dir: two_hands/demos, count: 8, seed: 7000}
generator: {module: sparta_bt.stress, scenario: two_hands, switches: {}, decimals: 5}
# Each hand's carry is a chain (its grasp, then its release); the two chains may come in
# any order or interleave. Here both objects are always held at once (the second grasp
# comes before the first release). A release at the very same frame would make one Add of
# both objects; the releases here are always at least 0.1 s apart.
reference:
  - unordered:
      - [{objects: [cup], to: left_hand, reference: [left_hand]}, {objects: [cup], to: world, reference: [coaster]}]
      - [{objects: [bowl], to: right_hand, reference: [right_hand]}, {objects: [bowl], to: world, reference: [mat]}]
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 20.0, mode: parallel, distractors: [keys, book, jar]}
  demo_01.csv: {rate: 30.0, mode: offset, distractors: [apple, phone]}
  demo_02.csv: {rate: 30.0, mode: offset, distractors: [keys, bottle, book]}
  demo_03.csv: {rate: 20.0, mode: offset, distractors: [sponge, bottle]}
  demo_04.csv: {rate: 60.0, mode: parallel, distractors: [apple]}
  demo_05.csv: {rate: 20.0, mode: offset, distractors: [book]}
  demo_06.csv: {rate: 60.0, mode: parallel, distractors: [keys]}
  demo_07.csv: {rate: 30.0, mode: parallel, distractors: [phone, remote, keys]}
