# Stress set 'handover', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_handover
description: The right hand picks the box and hands it to the left, which puts it on the tray.
demos: {dir: handover/demos, count: 8, seed: 7200}
generator: {module: sparta_bt.stress, scenario: handover, switches: {}, decimals: 5}
# The events are add(box -> right_hand), merge(left_hand, right_hand), split(left_hand,
# right_hand), add(box -> world): when the left hand takes the box, the box does not join a
# graph - the two hands' graphs merge - and when the right lets go, the graphs split and the
# box stays with the left. A correct skeleton has four steps: the grasp by the right hand,
# the left hand joining it (a merge step), the right letting go (a split step, relative to
# whatever world objects it finds most certain) and the placement on the tray.
reference:
  - {objects: [box], to: right_hand, reference: [right_hand]}
  - {type: merge, objects: [box], to: left_hand, reference: [left_hand]}
  - {type: split, objects: [box], to: right_hand, reference: []}
  - {objects: [box], to: world, reference: [tray]}
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 60.0, distractors: [keys, sponge]}
  demo_01.csv: {rate: 20.0, distractors: [keys, book]}
  demo_02.csv: {rate: 20.0, distractors: [bottle]}
  demo_03.csv: {rate: 60.0, distractors: [keys]}
  demo_04.csv: {rate: 30.0, distractors: [jar, remote, sponge]}
  demo_05.csv: {rate: 30.0, distractors: [jar, keys]}
  demo_06.csv: {rate: 20.0, distractors: [jar, sponge]}
  demo_07.csv: {rate: 30.0, distractors: [sponge, remote]}
