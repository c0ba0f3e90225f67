# Stress set 'glitchy', written by sparta_bt.stress (regenerate: python -m sparta_bt.stress tasks/stress).
name: stress_glitchy
description: The right hand puts the block on the plate, in tracking with jumps and dropouts, after a hand brushes a distractor.
demos: {dir: glitchy/demos, count: 8, seed: 7100}
generator: {module: sparta_bt.stress, scenario: glitchy, switches: {}, decimals: 5}
# The brush is not a grasp: no step for the brushed distractor.
reference:
  - {objects: [block], to: right_hand, reference: [right_hand]}
  - {objects: [block], to: world, reference: [plate]}
# per demonstration: recording rate (Hz) and what was varied
takes:
  demo_00.csv: {rate: 30.0, brush: right_hand, brushed: book, glitches: 11, dropouts: 8, distractors: [book, bottle]}
  demo_01.csv: {rate: 30.0, brush: right_hand, brushed: book, glitches: 11, dropouts: 15, distractors: [book, jar, remote]}
  demo_02.csv: {rate: 20.0, brush: left_hand, brushed: phone, glitches: 8, dropouts: 7, distractors: [phone, bottle, remote]}
  demo_03.csv: {rate: 30.0, brush: left_hand, brushed: book, glitches: 11, dropouts: 16, distractors: [book]}
  demo_04.csv: {rate: 20.0, brush: right_hand, brushed: bottle, glitches: 10, dropouts: 9, distractors: [bottle, apple, jar]}
  demo_05.csv: {rate: 20.0, brush: left_hand, brushed: bottle, glitches: 4, dropouts: 3, distractors: [bottle, sponge, phone]}
  demo_06.csv: {rate: 60.0, brush: left_hand, brushed: keys, glitches: 10, dropouts: 4, distractors: [keys, apple]}
  demo_07.csv: {rate: 60.0, brush: left_hand, brushed: phone, glitches: 5, dropouts: 6, distractors: [phone, apple]}
