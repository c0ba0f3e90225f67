# Stress set 'one_failed', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_one_failed
description: The block onto the plate, then the lid onto the block; one recording of the set failed.
demos: {dir: one_failed/demos, count: 8, seed: 7500}
generator: {module: sparta_bt.stress, scenario: one_failed, switches: {}, decimals: 5}
# What the person did in every demonstration, the corrupted one included.
reference:
  - {objects: [block], to: right_hand, reference: [right_hand]}
  - {objects: [block], to: world, reference: [plate]}
  - {objects: [lid], to: right_hand, reference: [right_hand]}
  - {objects: [lid], to: world, reference: [block]}
corrupted: [demo_04.csv]
corruption: frozen
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 60.0, distractors: [book, phone, remote]}
  demo_01.csv: {rate: 20.0, distractors: [apple, book]}
  demo_02.csv: {rate: 30.0, distractors: [keys]}
  demo_03.csv: {rate: 60.0, distractors: [remote, jar]}
  demo_04.csv: {rate: 20.0, distractors: [bottle, remote, phone], corruption: frozen}
  demo_05.csv: {rate: 20.0, distractors: [keys, bottle]}
  demo_06.csv: {rate: 30.0, distractors: [remote, phone, bottle]}
  demo_07.csv: {rate: 30.0, distractors: [book, sponge, remote]}
