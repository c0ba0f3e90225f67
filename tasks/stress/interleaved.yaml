# Stress set 'interleaved', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_interleaved
description: The left hand lays the fork left of the plate, the right the knife right of it, in varying interleavings.
demos: {dir: interleaved/demos, count: 8, seed: 7300}
generator: {module: sparta_bt.stress, scenario: interleaved, switches: {}, decimals: 5}
# The demonstrations show the four events in all six orders that put each grasp before its
# release: each hand's carry is a chain (grasp, then release), and the chains interleave.
reference:
  - unordered:
      - [{objects: [fork], to: left_hand, reference: [left_hand]}, {objects: [fork], to: world, reference: [plate]}]
      - [{objects: [knife], to: right_hand, reference: [right_hand]}, {objects: [knife], to: world, reference: [plate]}]
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 30.0, order: Gk Gf Rk Rf, distractors: [keys, sponge, book]}
  demo_01.csv: {rate: 60.0, order: Gk Gf Rf Rk, distractors: [book]}
  demo_02.csv: {rate: 20.0, order: Gf Rf Gk Rk, distractors: [book, apple]}
  demo_03.csv: {rate: 20.0, order: Gf Gk Rf Rk, distractors: [phone]}
  demo_04.csv: {rate: 20.0, order: Gf Gk Rk Rf, distractors: [remote]}
  demo_05.csv: {rate: 60.0, order: Gk Rk Gf Rf, distractors: [keys, apple]}
  demo_06.csv: {rate: 30.0, order: Gk Gf Rk Rf, distractors: [book]}
  demo_07.csv: {rate: 30.0, order: Gk Gf Rf Rk, distractors: [apple]}
